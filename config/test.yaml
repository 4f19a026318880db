# Tiny config for CI: runs end to end in seconds.
initial_states:
  n: 32
  phi: ["0.30", "0.45"]
  seeds: 2
  equil_sweeps: 500
  sweeps: 2000
