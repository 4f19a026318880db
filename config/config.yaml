# Default study: small enough for one 2-core machine in minutes (`make study`).
# Honest labels: every figure and table says N and the number of configurations.
initial_states:
  n: 256
  phi: ["0.26", "0.35", "0.45", "0.50", "0.54", "0.58"]
  seeds: 3
  equil_sweeps: 1000
  sweeps: 2000
shear:
  phi: ["0.45", "0.50", "0.54", "0.58"]   # sheared to steady state (subset of initial_states.phi)
  dgamma: 5.0e-5
  strain: 2.0
  ftol: 1.0e-10
  snapshot_every: 0.1
  snapshot_from: 1.0      # steady-state snapshots: strain 1.0 .. 2.0
analysis:
  tol: 1.0e-5             # the paper's contact tolerance
