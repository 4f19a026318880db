# Paper-size study (N = 2000, 20 seeds x 50 steady snapshots = 1000 configurations per
# point): every density of Table I; 0.61 and 0.627 by the LS route (ls-compress of the 0.45
# fluid, then gen-hs --from), as in Methods.
# Run on a cluster: snakemake --profile profiles/slurm --configfile config/paper.yaml
#
# Configurations from snapshots rather than runs (issue 15, bench/RESULTS.md "Decorrelation
# strain of the steady state"): in the N = 2000 steady states (d_gamma = 5e-5, phi = 0.45-0.59)
# the stress, energy and Z decorrelate over g = 2 x integrated correlation strain = 0.07-0.15
# at phi >= 0.54 (stress at 0.45/0.50: 0.21-0.27), so snapshots 0.15 apart carry about one
# independent sample each, and the steady state does not remember its start. The paper's
# numbers of configurations therefore come from 20 runs x 50 snapshots: 1000 per point for
# Fig. 3d / SI Fig. 6 (the paper: 1000) at every N, and as many for Table I and Figs. 1-3
# (the paper: 50-70); Fig. 3b's 20 (one refined state per run) and Fig. 4's 10 (dem.seeds)
# are runs. (Before: 50 runs x 16 snapshots 0.1 apart, whose neighbours correlate at
# C(0.1) = 0.2-0.7: 800 snapshots, about 580 independent samples, at the same cost.)
initial_states:
  n: 2000
  phi: ["0.26", "0.45", "0.50", "0.54", "0.56", "0.58", "0.59", "0.61", "0.627"]
  seeds: 20             # runs per point (Fig. 3b: 20 configurations, one per run)
  equil_sweeps: 1000
  sweeps: 4000
  ls_above: 0.60
  ls_rate: 0.01
shear:
  phi: ["0.45", "0.50", "0.54", "0.56", "0.58", "0.59", "0.61", "0.627"]
  dgamma: 5.0e-5
  strain: 8.4            # 50 snapshots per run: 1.05, 1.20, ..., 8.25 and the final state 8.4
  ftol: 1.0e-10
  snapshot_every: 0.15   # >= the decorrelation strain g at phi >= 0.54 (bench/decorrelation.py)
  snapshot_from: 1.05    # past the transient (steady from strain ~0.5-1; a multiple of snapshot_every)
dem:           # Fig. 4, SI Figs. 3-5: mu from 0.01 to 100 in factors of 10, zeta_n = 0, 3, 30; 10 configurations
  phi: ["0.54", "0.56", "0.58", "0.59", "0.61", "0.627"]
  mu: [0.01, 0.1, 1, 10, 100]
  damping: [0, 3, 30]
  verdict: static         # jammed = the final contacts balance at the run's mu (force-balance); clock: dem-friction's stress/Z rule
  seeds: 10
  strain_step: 5.0e-5
  time: 1000
  record_every: 1
  iso:                    # Fig. 4 (d) ISO
    phi: "0.45"
    mu: [0.01, 0.1, 1, 10, 100]
    zeta_n: 3
    eta: 0.3
    growth_rate: 1.0e-4
    pressure: 1.0e-4
    seeds: 5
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
    strain_steps: [1.0e-7, 1.0e-6, 1.0e-5, 1.0e-4, 1.0e-3, 1.0e-2]
force_balance:  # issue 27: mu_min from geometry of the steady states (N = 2000: minutes per LP), the DEM final states, Fig. 3b
  facets: 16
  mu_rtol: 1.0e-2
  mu_ceiling: 100
points: config/points-paper.tsv   # extra grid points (d_gamma dependence at 0.58) -> results/grid.csv
analysis:
  tol: 1.0e-5
jamming:
  rates: [0.1, 0.01, 0.001]
figure1:
  phi: "0.58"
  snapshot_every: 0.01
  strains: ["0", "0.05", "0.1", "0.15", "0.2", "0.3", "0.41", "1.0"]
refine:
  phi: ["0.54", "0.58", "0.61"]
  log_min: 1.0e-14
  steps:   # 2000 steps each, |F|_2 tolerance scaled with the step
    - {dgamma: "5e-5", strain: 0.1, ftol: 1.0e-10}
    - {dgamma: "5e-7", strain: 1.0e-3, ftol: 1.0e-12}
    - {dgamma: "5e-9", strain: 1.0e-5, ftol: 1.0e-13}
    - {dgamma: "5e-12", strain: 1.0e-8, ftol: 1.0e-14}
percolation:   # Fig. 3d, SI Fig. 6: N = 256, 2000, 5000; 20 runs x 50 snapshots = 1000 configurations per point (the paper's)
  sizes: [256, 2000, 5000]
  # The extra sizes at the densities that bracket both thresholds (D + 1 = 4: between 0.45
  # and 0.50 at N = 2000, P = 0 / 0.82, the paper 0.53; Z >= 6 near 0.585), not at 0.627,
  # 0.04 above the Z >= 6 threshold, which does not move the crossing. N = 2000 keeps all 8
  # (shear.phi). 0.627 is the costliest density per step (0.61 costs 2.4x 0.59 per step).
  phi: ["0.45", "0.50", "0.54", "0.56", "0.58", "0.59", "0.61"]
forces:        # Fig. 3b: the paper's d_gamma = 5e-12 (the last refine step, reused)
  phi: ["0.50", "0.54", "0.56", "0.58", "0.61"]
  dgamma: "5e-12"
  strain: 1.0e-8
  ftol: 1.0e-14
  dem: {mu: 10, damping: 3}   # a 4th reading: normal forces of the jammed DEM final states there (Fig. 4's runs)
