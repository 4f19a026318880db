# Paper-size study (N = 2000, 50 seeds). Densities above 0.60 (0.61, 0.627) need
# ls-compress + gen-hs --from (issue 3) and join the grid when that rule lands.
initial_states:
  n: 2000
  phi: ["0.26", "0.45", "0.50", "0.54", "0.56", "0.58", "0.59"]
  seeds: 50
  equil_sweeps: 1000
  sweeps: 4000
shear:
  phi: ["0.45", "0.50", "0.54", "0.56", "0.58", "0.59"]
  dgamma: 5.0e-5
  strain: 3.0
  ftol: 1.0e-10
  snapshot_every: 0.1
  snapshot_from: 1.5
analysis:
  tol: 1.0e-5
