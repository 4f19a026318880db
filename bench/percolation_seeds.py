#!/usr/bin/python3
"""Percolation per seed (issue 28: errors with the run as the independent unit).

For every (N, phi, seed) state found by the size patterns, `percolate --rule RULE --tol 1e-5
--frames all --format json` (the workflow's rule percolate on the same files: every snapshot of a
run), and one row per state: how many of its snapshots percolate. The snapshots of one run are
correlated (bench/RESULTS.md, "Decorrelation strain": about 7-8 independent samples in 11), so
scripts/fidelity_error_bounds.py takes the seed, not the snapshot, as the unit of its errors.

Usage: /usr/bin/python3 bench/percolation_seeds.py DGAMMA "PHIS" "SEEDS" RULE N=PATTERN... > percolation_seeds.csv
  PATTERN has {phi}, {seed} and {dgamma}; a state that is not there is skipped (stderr says so).
  e.g. bench/percolation_seeds.py 1e-5 "0.56 0.58 0.59 0.61" "1 2 3 4 5" z6 \\
         "500=RUN/results/shear/n~500/phi~{phi}/dgamma~{dgamma}/mu~0/damping~0/seed~{seed}.h5md" \\
         "2000=validation/n2000/states/phi~{phi}/seed~{seed}/dgamma~{dgamma}.h5md"
Header (--header-only prints it): rule,dgamma,n,phi,seed,configurations,percolating,selected_fraction"""
import json
import os
import subprocess
import sys

HEADER = "rule,dgamma,n,phi,seed,configurations,percolating,selected_fraction"
if sys.argv[1:] == ["--header-only"]:
    print(HEADER)
    sys.exit(0)
BIN = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bin")
dgamma, phis, seeds, rule = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), sys.argv[4]
sizes = [a.split("=", 1) for a in sys.argv[5:]]
print(HEADER)
for n, pattern in sizes:
    for phi in phis:
        for seed in seeds:
            path = pattern.format(phi=phi, seed=seed, dgamma=dgamma)
            if not os.path.exists(path):
                print("percolation_seeds: skipped, no %s" % path, file=sys.stderr)
                continue
            r = subprocess.run([os.path.join(BIN, "percolate"), "--tol", "1e-5", "--rule", rule, "--frames", "all",
                                "--format", "json", path], capture_output=True, text=True)
            if r.returncode != 0:
                raise SystemExit("percolation_seeds: %s: %s" % (path, r.stderr.strip().splitlines()[-1]))
            confs = json.loads(r.stdout)["per_configuration"]
            if any(c["n"] != int(n) for c in confs):
                raise SystemExit("percolation_seeds: %s holds N = %d, not %s" % (path, confs[0]["n"], n))
            sel = sum(c["selected"] / c["n"] for c in confs) / len(confs)
            print("%s,%s,%s,%s,%s,%d,%d,%.4f" % (rule, dgamma, n, phi, seed, len(confs),
                                                 sum(bool(c["percolates"]) for c in confs), sel))
            sys.stdout.flush()
