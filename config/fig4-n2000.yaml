# Fig. 4's steady states at N = 2000 (issue 26): the seven densities the issue asks for
# (0.55 ... 0.627, with 0.57, which config/reference.yaml never ran), 3 seeds each, sheared at
# the paper's 5e-5 to strain 2 and continued at 1e-5 for 0.2 (the DEM's input, Fig. 4's caption).
# Everything else is config/reference.yaml's: a seed here is the same state as there (same
# paths, same commands), so the two run directories merge. The states that finish are committed
# under validation/n2000/states/ (scripts/n2000-states.sh, which runs them one at a time).
initial_states:
  n: 2000
  phi: ["0.45", "0.55", "0.56", "0.57", "0.58", "0.59", "0.61", "0.627"]
  seeds: 3
  equil_sweeps: 1000
  sweeps: 4000
  ls_above: 0.60          # 0.61 and 0.627: LS jamming of the 0.45 fluid, then gen-hs --from
  ls_rate: 0.01
shear:
  phi: ["0.55", "0.56", "0.57", "0.58", "0.59", "0.61", "0.627"]
  dgamma: 5.0e-5          # the paper's
  strain: 2.0
  ftol: 1.0e-10
  snapshot_every: 0.1
  snapshot_from: 1.0      # 11 snapshots per run, strain 1.0 .. 2.0
  restore: {n: 2000, dir: validation/n2000/states}   # the committed states (scripts/n2000-states.sh): no AQS where one exists
  continued:              # the same states continued at d_gamma = 1e-5 (Fig. 4 (c)'s caption; Z vs d_gamma)
    - {dgamma: 1.0e-5, strain: 0.2, ftol: 1.0e-10, snapshot_every: 0.02, snapshot_from: 0.1}
dem:                      # Fig. 4: mu from 0.01 to 100 in factors of 10, zeta_n = 0, 3, 30
  phi: ["0.55", "0.56", "0.57", "0.58", "0.59", "0.61", "0.627"]
  mu: [0.01, 0.1, 1, 10, 100]
  damping: [0, 3, 30]
  seeds: 3
  dgamma: 1.0e-5          # DEM from the continued d_gamma = 1e-5 states (Fig. 4 caption)
  strain_step: 5.0e-5
  time: 200
  record_every: 1
  iso:                    # Fig. 4 (d) ISO, as in config.yaml, at N = 2000
    phi: "0.45"
    mu: [0.1, 1, 10, 100]
    zeta_n: 3
    eta: 0.3
    growth_rate: 1.0e-4
    pressure: 1.0e-4
    seeds: 3
  solvent:               # Fig. 4 (c) "zeta_n = 3, eta = 3": the 5e-12 refined states, mu well above threshold
    dgamma: "5e-12"
    mu: 10
    zeta_n: 3
    eta: 3
  series:
    - {name: si_fig3, phi: "0.627", damping: 0}
    - {name: si_fig4, phi: "0.58", damping: 0}
    - {name: si_fig5, phi: "0.58", damping: 3}
  modulus:
    phi: "0.61"
    mu: 10
    damping: 3
    strain_steps: [1.0e-6, 1.0e-5, 1.0e-4, 1.0e-3, 1.0e-2]
analysis:
  tol: 1.0e-5
jamming:
  rates: [0.1, 0.01]
figure1:
  phi: "0.58"
  snapshot_every: 0.01
  strains: ["0", "0.05", "0.1", "0.15", "0.2", "0.3", "0.41", "1.0"]
refine:                   # SI Fig. 2 and the Z offset experiments: d_gamma down to the paper's 5e-12
  phi: ["0.58"]
  log_min: 1.0e-14
  steps:
    - {dgamma: "5e-7", strain: 1.0e-3, ftol: 1.0e-12}
    - {dgamma: "5e-9", strain: 1.0e-5, ftol: 1.0e-13}
    - {dgamma: "5e-12", strain: 1.0e-8, ftol: 1.0e-14}
percolation:              # Fig. 3d, SI Fig. 6: three sizes around the crossings near 0.585 (Z >= 6)
  sizes: [500, 1000, 2000]  # and 0.45-0.54 for D + 1 = 4 (the paper's 0.53; ours: P = 0 at 0.45, 0.6-0.8 at 0.50)
  phi: ["0.56", "0.58", "0.59", "0.61"]
  continued:              # the Z >= 6 crossing at the continued step too (N = 2000, 0.59: P = 0.22 at 5e-5, 0.80 at 1e-5)
    dgamma: 1.0e-5
    phi: ["0.56", "0.58", "0.59", "0.61"]
forces:                   # Fig. 3b: the paper's d_gamma = 5e-12 (the last refine step), both readings
  phi: ["0.58"]           # of its compression (protocols)
  dgamma: "5e-12"
  strain: 1.0e-8
  ftol: 1.0e-14
  dem: {mu: 10, damping: 3}   # a 4th reading: normal forces of the jammed DEM final states there (Fig. 4's runs)
