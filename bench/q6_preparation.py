#!/usr/bin/python3
"""Q6 of the initial hard-sphere states against Q6 of the AQS steady states made from them
(issue 16: the factor 2 between our Table I Q6 and the paper's). For every seed of every
density of a reference-study results directory: the global Q6 of the initial fluid and of each
steady-state snapshot, with bonds up to --cutoff (1.4 sigma: the first minimum of g(r), so that
an unsheared fluid has bonds at all; the contact bonds give the same picture, docs/fidelity.md).

Usage: bench/q6_preparation.py RESULTS_DIR [--n 2000] [--dgamma 5e-5] [--cutoff 1.4] > q6.csv
(fabric from bin/ on PATH). One row per (phi, seed): phi, seed, q6_fluid, q6_sheared_first,
q6_sheared_mean, q6_sheared_min, q6_sheared_max, snapshots."""
import argparse
import glob
import json
import os
import re
import subprocess
import sys


def q6(path, cutoff, frames):
    out = subprocess.run(["fabric", "--tol", "1e-5", "--q6-cutoff", str(cutoff), "--frames", frames, "--format", "json",
                          path], check=True, capture_output=True, text=True).stdout
    return [r["Q6"] for r in json.loads(out)["per_file"]]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("results")
    ap.add_argument("--n", default="2000")
    ap.add_argument("--dgamma", default="5e-5")
    ap.add_argument("--cutoff", type=float, default=1.4)
    a = ap.parse_args()
    print("phi,seed,q6_fluid,q6_sheared_first,q6_sheared_mean,q6_sheared_min,q6_sheared_max,snapshots")
    pattern = os.path.join(a.results, "shear", "n~%s" % a.n, "phi~*", "dgamma~%s" % a.dgamma, "mu~0", "damping~0",
                           "seed~*.h5md")
    for path in sorted(glob.glob(pattern)):
        phi, seed = re.search(r"phi~([^/]+)/.*seed~(\d+)\.h5$", path).groups()
        fluid = os.path.join(a.results, "fluid", "N%s" % a.n, "phi%s_seed%s.h5md" % (phi, seed))
        if not os.path.exists(fluid):
            print("q6_preparation: no initial state %s for %s" % (fluid, path), file=sys.stderr)
            continue
        try:
            q0 = q6(fluid, a.cutoff, "last")[0]
            qs = q6(path, a.cutoff, "all")
        except subprocess.CalledProcessError as e:  # e.g. a run still going (a checkpoint)
            print("q6_preparation: skipped %s: %s" % (path, e.stderr.strip().splitlines()[-1]), file=sys.stderr)
            continue
        print("%s,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%d" % (phi, seed, q0, qs[0], sum(qs) / len(qs), min(qs), max(qs), len(qs)))


main()
