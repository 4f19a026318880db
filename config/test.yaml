# Tiny config for CI: runs end to end in well under two minutes.
initial_states:
  n: 64
  phi: ["0.30", "0.45", "0.50", "0.61"]
  seeds: 2
  equil_sweeps: 300
  sweeps: 1000
  ls_above: 0.60
  ls_rate: 0.01
shear:
  phi: ["0.45", "0.50", "0.61"]
  dgamma: 1.0e-3
  strain: 0.2
  ftol: 1.0e-10
  snapshot_every: 0.05
  snapshot_from: 0.1
dem:
  phi: ["0.50", "0.61"]
  mu: [1]
  damping: [0, 3]
  verdict: static         # jammed = the final contacts balance at the run's mu (force-balance); clock: dem-friction's stress/Z rule
  seeds: 1
  strain_step: 5.0e-5
  time: 20
  record_every: 1
  iso:
    phi: "0.50"
    mu: [10]
    zeta_n: 3
    eta: 0.3
    growth_rate: 1.0e-3
    pressure: 1.0e-4
    seeds: 1
  solvent:
    dgamma: "1e-5"
    mu: 1
    zeta_n: 3
    eta: 3
  series:
    - {name: si_fig3, phi: "0.61", damping: 0}
  modulus:
    phi: "0.61"
    mu: 1
    damping: 3
    strain_steps: [1.0e-5, 1.0e-3]
points: config/test-points.tsv   # extra grid points (TSV: n, phi, dgamma, seeds, mu, damping) -> results/grid.csv
force_balance:            # mu_min of the steady states of dem.phi, the DEM final states, Fig. 3b "balanced"
  facets: 8
  mu_rtol: 5.0e-2
  mu_ceiling: 100
analysis:
  tol: 1.0e-5
jamming:
  rates: [0.1, 0.01]
figure1:
  phi: "0.50"
  snapshot_every: 0.05
  strains: ["0", "0.05", "0.1"]
refine:
  phi: ["0.50"]
  log_min: 1.0e-10
  steps:
    - {dgamma: "1e-3", strain: 0.01, ftol: 1.0e-10}
    - {dgamma: "1e-5", strain: 1.0e-4, ftol: 1.0e-12}
percolation:
  sizes: [32, 64]
forces:
  phi: ["0.50", "0.61"]
  dgamma: "1e-5"          # = the second refine step (reused at 0.50)
  strain: 1.0e-4
  ftol: 1.0e-12
  dem: {mu: 1, damping: 3}   # a 4th reading: normal forces of the jammed DEM final states there (Fig. 4's runs)
