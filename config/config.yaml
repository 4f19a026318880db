# Default study: small enough for one 2-core machine in minutes.
initial_states:
  n: 256
  phi: ["0.26", "0.35", "0.45", "0.50", "0.55"]
  seeds: 2
  equil_sweeps: 1000
  sweeps: 2000
