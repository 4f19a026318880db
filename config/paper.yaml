# Paper-size initial states (N = 2000, 50 seeds). Densities above 0.60 (0.61, 0.627)
# need ls-compress + gen-hs --from (issue 3) and join when that rule lands.
initial_states:
  n: 2000
  phi: ["0.26", "0.45", "0.50", "0.54", "0.56", "0.58", "0.59"]
  seeds: 50
  equil_sweeps: 1000
  sweeps: 4000
