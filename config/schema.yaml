$schema: "http://json-schema.org/draft-07/schema#"
description: shearjam study configuration
definitions:
  phi_list:
    type: array
    minItems: 1
    items: {type: string, pattern: "^0\\.[0-9]+$"}
type: object
properties:
  initial_states:
    type: object
    properties:
      n: {type: integer, minimum: 1, maximum: 10000000,
          description: "spheres per state; 1e7 (about 2 GB per state in memory) is the most one node holds"}
      phi: {$ref: "#/definitions/phi_list"}
      seeds: {type: integer, minimum: 1}
      equil_sweeps: {type: integer, minimum: 0}
      sweeps: {type: integer, minimum: 1}
      ls_above: {type: number, minimum: 0, maximum: 0.64, default: 0.60,
                 description: "densities above it come from LS jamming + gen-hs --from"}
      ls_rate: {type: number, exclusiveMinimum: 0, default: 0.01}
    required: [n, phi, seeds, equil_sweeps, sweeps]
    additionalProperties: false
  shear:
    type: object
    properties:
      phi: {$ref: "#/definitions/phi_list"}
      dgamma: {type: number, exclusiveMinimum: 0, maximum: 0.1}
      strain: {type: number, exclusiveMinimum: 0}
      ftol: {type: number, exclusiveMinimum: 0}
      snapshot_every: {type: number, exclusiveMinimum: 0}
      snapshot_from: {type: number, minimum: 0}
      continued:
        type: array
        description: "steady states continued with a smaller strain step (grid rows of their own dgamma)"
        items:
          type: object
          properties:
            dgamma: {type: number, exclusiveMinimum: 0, maximum: 0.1}
            strain: {type: number, exclusiveMinimum: 0}
            ftol: {type: number, exclusiveMinimum: 0}
            snapshot_every: {type: number, exclusiveMinimum: 0}
            snapshot_from: {type: number, minimum: 0}
            phi: {$ref: "#/definitions/phi_list"}
          required: [dgamma, strain, ftol, snapshot_every, snapshot_from]
          additionalProperties: false
      restore:
        type: object
        description: "steady states from a committed archive (DIR/phi~PHI/seed~S/dgamma~D.h5md, scripts/n2000-states.sh) at N = n instead of AQS runs, where the archive has them; checked against this recipe"
        properties:
          n: {type: integer, minimum: 1}
          dir: {type: string}
        required: [n, dir]
        additionalProperties: false
    required: [phi, dgamma, strain, ftol, snapshot_every, snapshot_from]
    additionalProperties: false
  analysis:
    type: object
    properties:
      tol: {type: number, minimum: 0}
    required: [tol]
    additionalProperties: false
  jamming:
    type: object
    properties:
      rates: {type: array, items: {type: number, exclusiveMinimum: 0}}
    required: [rates]
    additionalProperties: false
  figure1:
    type: object
    properties:
      phi: {type: string, pattern: "^0\\.[0-9]+$"}
      snapshot_every: {type: number, exclusiveMinimum: 0}
      strains: {type: array, minItems: 1, items: {type: string, pattern: "^[0-9]+(\\.[0-9]+)?$"}}
    required: [phi, snapshot_every, strains]
    additionalProperties: false
  refine:
    type: object
    properties:
      phi: {$ref: "#/definitions/phi_list"}
      log_min: {type: number, exclusiveMinimum: 0}
      steps:
        type: array
        minItems: 1
        items:
          type: object
          properties:
            dgamma: {type: string, pattern: "^[0-9.]+e-[0-9]+$"}
            strain: {type: number, exclusiveMinimum: 0}
            ftol: {type: number, exclusiveMinimum: 0}
          required: [dgamma, strain, ftol]
          additionalProperties: false
    required: [phi, log_min, steps]
    additionalProperties: false
  percolation:
    type: object
    description: "Fig. 3d and SI Fig. 6 at several system sizes (shear recipe and seeds as above)"
    properties:
      sizes: {type: array, minItems: 1, items: {type: integer, minimum: 1, maximum: 10000000}}
      phi: {$ref: "#/definitions/phi_list"}
      continued:
        type: object
        description: "Fig. 3d also at a shear.continued step: every size continued at these densities"
        properties:
          dgamma: {type: number, exclusiveMinimum: 0, maximum: 0.1}
          phi: {$ref: "#/definitions/phi_list"}
        required: [dgamma, phi]
        additionalProperties: false
    required: [sizes]
    additionalProperties: false
  forces:
    type: object
    description: "Fig. 3b: steady states at phi refined with strain step dgamma, then contact forces"
    properties:
      phi: {$ref: "#/definitions/phi_list"}
      dgamma: {type: string, pattern: "^[0-9.]+e-[0-9]+$"}
      strain: {type: number, exclusiveMinimum: 0}
      ftol: {type: number, exclusiveMinimum: 0}
      protocols:
        type: array
        minItems: 1
        items: {type: string, enum: [relaxed, rescaled, balanced, dem]}
        description: "contact forces after the scaling by 1 + tol: relaxed (minimised again) and/or rescaled (of the scaled state as it is; aqs-shear --contact-forces), and/or balanced (force-balance's network at the least mu; needs force_balance), and/or dem (the normal forces of the jammed DEM final states at forces.dem; needs forces.dem and dem). Default: relaxed, rescaled, balanced with a force_balance section, dem with forces.dem"
      dem:
        type: object
        description: "Fig. 3b's dem reading: the DEM runs of the grid (a point of dem.mu x dem.damping) whose final states' normal forces are pooled, over the runs dem-friction judges jammed"
        properties:
          mu: {type: number, exclusiveMinimum: 0}
          damping: {type: number, minimum: 0}
        required: [mu, damping]
        additionalProperties: false
    required: [phi, dgamma, strain, ftol]
    additionalProperties: false
  force_balance:
    type: object
    description: "issue 27: force-balance --find-mu on the steady states of dem.phi (contacts r < sigma + analysis.tol), the DEM final states (their own contacts) and the refined states of forces (Fig. 3b 'balanced')"
    properties:
      facets: {type: integer, minimum: 3, maximum: 256, default: 16,
               description: "K of the polygonal friction cone: the bracket's relative gap is 1 - cos(pi/K) (8: 7.6 %, 16: 1.9 %)"}
      mu_rtol: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0e-2,
                description: "bisection stop, hi / lo <= 1 + mu_rtol"}
      mu_ceiling: {type: number, exclusiveMinimum: 0, default: 1000,
                   description: "infeasible at this mu: the verdict is infeasible (no mu_min)"}
      steady_states: {type: boolean, default: true,
                      description: "also --find-mu on the frictionless steady states (Fig. 4 (a)'s mu_min) and Fig. 3b's balanced reading; false: only the DEM final states (one test each, seconds at N = 2000 with their own forces)"}
      dem_balance_tol: {type: number, minimum: 0, exclusiveMaximum: 1, default: 0,
                        description: "DEM final states: net force and torque/radius accepted up to this fraction of the mean normal force"}
    additionalProperties: false
  dem:
    type: object
    description: "Fig. 4, SI Figs. 3-5: the steady states at phi under friction mu and normal damping (dem-friction)"
    properties:
      phi: {$ref: "#/definitions/phi_list"}
      mu: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
      damping: {type: array, minItems: 1, items: {type: number, minimum: 0}}
      seeds: {type: integer, minimum: 1}
      strain_step: {type: number, minimum: 0}
      verdict: {type: string, enum: [clock, static], default: clock,
                description: "Fig. 4's jammed verdict per run: clock (dem-friction: stress >= 0.1 of its start and Z >= 0.5 Z0 over the last tenth of the run) or static (force-balance: the final contacts carry a balanced network with |f_t| <= mu f_n at the run's mu; needs force_balance)"}
      normal_force: {type: string, enum: [linear, clipped], default: linear,
                     description: "linear: the SI's equation (and LAMMPS); clipped: F_n >= 0 (dem-friction --normal-force)"}
      sliding: {type: string, enum: [lammps, cap], default: lammps,
                description: "the tangential spring after a slip (dem-friction --sliding)"}
      dgamma: {type: number, exclusiveMinimum: 0, maximum: 0.1,
               description: "strain step of the frictionless steady states the DEM starts from (default shear.dgamma; else a shear.continued step)"}
      time: {type: number, exclusiveMinimum: 0}
      record_every: {type: number, exclusiveMinimum: 0}
      iso:
        type: object
        description: "Fig. 4 (d) ISO: isotropic frictional jammed packings by growth from a fluid at phi (dem-compress), per mu"
        properties:
          phi: {type: string, pattern: "^0\\.[0-9]+$", description: "the fluid the growth starts from"}
          mu: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
          zeta_n: {type: number, minimum: 0}
          eta: {type: number, minimum: 0, description: "solvent drag: the packing comes to rest (dem-compress --eta)"}
          growth_rate: {type: number, exclusiveMinimum: 0}
          pressure: {type: number, exclusiveMinimum: 0}
          seeds: {type: integer, minimum: 1}
        required: [phi, mu, zeta_n, eta, growth_rate, pressure, seeds]
        additionalProperties: false
      solvent:
        type: object
        description: "Fig. 4 (c), the curve zeta_n = 3, eta = 3: steady states refined with a tiny strain step, DEM with solvent drag at a mu well above threshold (rule dem_solvent)"
        properties:
          dgamma: {type: string, pattern: "^[0-9.]+e-[0-9]+$", description: "the refinement step (one of refine.steps; the caption: 1e-12)"}
          mu: {type: number, exclusiveMinimum: 0}
          zeta_n: {type: number, minimum: 0}
          eta: {type: number, exclusiveMinimum: 0, description: "solvent drag (dem-friction --eta)"}
        required: [dgamma, mu, zeta_n, eta]
        additionalProperties: false
      series:
        type: array
        description: "SI Figs. 3-5: stress and Z against time for every mu at one (phi, damping) each"
        items:
          type: object
          properties:
            name: {type: string, pattern: "^[a-z0-9_]+$"}
            phi: {type: string, pattern: "^0\\.[0-9]+$"}
            damping: {type: number, minimum: 0}
          required: [name, phi, damping]
          additionalProperties: false
      modulus:
        type: object
        description: "SI Fig. 7: DEM at one (phi, mu, damping) over several applied strain steps"
        properties:
          phi: {type: string, pattern: "^0\\.[0-9]+$"}
          mu: {type: number, exclusiveMinimum: 0}
          damping: {type: number, minimum: 0}
          strain_steps: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0, maximum: 0.1}}
        required: [phi, mu, damping, strain_steps]
        additionalProperties: false
    required: [phi, mu, damping, strain_step, time, record_every]
    additionalProperties: false
  points:
    type: string
    description: "TSV table of extra grid points (columns n, phi, dgamma, seeds; mu, damping reserved for DEM), sheared with the recipe of shear"
required: [initial_states, shear, analysis]
additionalProperties: false
