# Tiny config for CI: runs end to end in well under two minutes.
initial_states:
  n: 64
  phi: ["0.30", "0.45", "0.50"]
  seeds: 2
  equil_sweeps: 300
  sweeps: 1000
shear:
  phi: ["0.45", "0.50"]
  dgamma: 1.0e-3
  strain: 0.2
  ftol: 1.0e-10
  snapshot_every: 0.05
  snapshot_from: 0.1
analysis:
  tol: 1.0e-5
