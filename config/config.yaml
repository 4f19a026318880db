# Default study: small enough for one 2-core machine in minutes (`make study`).
# Honest labels: every figure and table says N and the number of configurations.
initial_states:
  n: 256
  phi: ["0.26", "0.35", "0.45", "0.50", "0.54", "0.58", "0.61"]
  seeds: 3
  equil_sweeps: 1000
  sweeps: 2000
  ls_above: 0.60          # above: LS jamming of the 0.45 fluid, then gen-hs --from (Methods)
  ls_rate: 0.01           # ls-compress rate of that jamming
shear:
  phi: ["0.45", "0.50", "0.54", "0.58", "0.61"]   # sheared to steady state (subset of initial_states.phi)
  dgamma: 5.0e-5
  strain: 2.0
  ftol: 1.0e-10
  snapshot_every: 0.1
  snapshot_from: 1.0      # steady-state snapshots: strain 1.0 .. 2.0
dem:                      # Fig. 4, SI Figs. 3-5: steady states under friction (dem-friction)
  phi: ["0.54", "0.58", "0.61"]
  mu: [0.1, 1, 10, 100]
  damping: [0, 3]         # zeta_n (zeta_t = zeta_n / 2)
  verdict: static         # jammed = the final contacts balance at the run's mu (force-balance); clock: dem-friction's stress/Z rule
  seeds: 3
  strain_step: 5.0e-5     # Delta gamma before the dynamics (the paper's)
  time: 200
  record_every: 1
  iso:                    # Fig. 4 (d) ISO: isotropic frictional jamming by growth (dem-compress)
    phi: "0.45"           # the fluid the growth starts from
    mu: [0.1, 1, 10]
    zeta_n: 3
    eta: 0.3              # solvent drag: the packing comes to rest
    growth_rate: 1.0e-4   # d ln(sigma)/dt
    pressure: 1.0e-4      # growth stops there (units kn / sigma)
    seeds: 2
  series:                 # SI Fig. 3 is at 0.627 in the paper; 0.61 is the densest state here
    - {name: si_fig3, phi: "0.61", damping: 0}
    - {name: si_fig4, phi: "0.58", damping: 0}
    - {name: si_fig5, phi: "0.58", damping: 3}
  modulus:                # SI Fig. 7: a jamming state over applied strain steps, per d_gamma of the grid
    phi: "0.61"
    mu: 10
    damping: 3
    strain_steps: [1.0e-6, 1.0e-5, 1.0e-4, 1.0e-3, 1.0e-2]
force_balance:            # issue 27: the least mu that balances each state's contacts, from geometry (force-balance)
  facets: 8               # K-gon friction cone: bracket gap 1 - cos(pi/K) = 7.6 % (16: 1.9 %, 2x the time)
  mu_rtol: 2.0e-2
  mu_ceiling: 100         # the largest mu of dem.mu: infeasible there = no jamming at any mu studied
points: config/points.tsv   # extra grid points (TSV: n, phi, dgamma, seeds, mu, damping) -> results/grid.csv
analysis:
  tol: 1.0e-5             # the paper's contact tolerance
jamming:                  # Fig. 3c: LS jamming of the final sheared states at these rates
  rates: [0.1, 0.01]
figure1:                  # Fig. 1: along the strain at one density
  phi: "0.58"
  snapshot_every: 0.05
  strains: ["0", "0.05", "0.1", "0.2", "0.4", "1.0"]
refine:                   # SI Fig. 2: steady states continued with smaller strain steps
  phi: ["0.58"]
  log_min: 1.0e-10        # smallest r/sigma - 1 of the log bins of g(r)
  steps:
    - {dgamma: "5e-5", strain: 0.05, ftol: 1.0e-10}
    - {dgamma: "5e-7", strain: 5.0e-4, ftol: 1.0e-12}
percolation:              # Fig. 3d, SI Fig. 6: one curve per N (same shear recipe and seeds)
  sizes: [128, 256]
forces:                   # Fig. 3b: steady states refined with a small strain step, then forces
  phi: ["0.50", "0.54", "0.58", "0.61"]
  dgamma: "5e-7"          # CHEAP STAND-IN for the paper's 5e-12 (config/paper.yaml); = a refine step
  strain: 5.0e-4
  ftol: 1.0e-12
  dem: {mu: 10, damping: 3}   # a 4th reading: normal forces of the jammed DEM final states there (Fig. 4's runs)
