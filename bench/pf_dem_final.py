#!/usr/bin/python3
"""Fig. 3b's question ("a peak at finite f above 0.55"?) asked of the DEM final states (issue 28,
experiment 2): P(f/<f>) of the normal contact forces a DEM run ends with, and of the balanced
network force-balance finds nearest them (--guess file: the DEM forces with their kinetic residue
removed), per (phi, zeta_n, mu, T), pooled over seeds. The frictionless readings of Fig. 3b
(relaxed, rescaled) are monotone at every density here; the paper's peak is the remaining
candidate reading.

Usage: bench/pf_dem_final.py OUT.csv --states DIR [--phis ...] [--seeds 1 2 3] [--mu 10]
       [--zeta-n 3] [--time 200]       (tools from bin/ on PATH)
DIR/phi~PHI/seed~S/dgamma~1e-5.h5md are the committed N = 2000 states (validation/n2000/states);
each is run by dem-friction as bench/fig4-static-verdict.sh runs it (diameters x (1 + 1e-5),
strain step 5e-5, linear normal force, LAMMPS sliding). One row per (phi, reading): the DEM's
verdicts, configurations, force-bearing contacts, the mode of P(f/<f>), P(first bin) / P(mode),
the weight above 2 <f> (scripts/force_stats.py), the witness's rounds and the wall time."""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import force_stats  # noqa: E402
import sjio  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
ap.add_argument("out")
ap.add_argument("--states", required=True)
ap.add_argument("--phis", nargs="+", default=["0.55", "0.56", "0.57", "0.58", "0.59", "0.61", "0.627"])
ap.add_argument("--seeds", nargs="+", default=["1", "2", "3"])
ap.add_argument("--mu", default="10")
ap.add_argument("--zeta-n", default="3")
ap.add_argument("--time", default="200")
a = ap.parse_args()


def run(cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


rows = []
with tempfile.TemporaryDirectory() as tmp:
    for phi in a.phis:
        pooled = {"dem": [], "balanced": []}
        verdicts, rounds, found, seconds = [], [], 0, 0.0
        for seed in a.seeds:
            src = os.path.join(a.states, "phi~%s" % phi, "seed~%s" % seed, "dgamma~1e-5.h5md")
            if not os.path.exists(src):
                continue
            t0 = time.time()
            start, dem, bal = (os.path.join(tmp, x) for x in ("start.h5", "dem.h5", "bal.h5"))
            run(["sj-convert", "--frame", "-1", "--format", "h5md", src, "-o", start])
            run(["dem-friction", "--mu", a.mu, "--zeta-n", a.zeta_n, "--compress", "1e-05", "--dgamma", "5e-05",
                 "--time", a.time, "--record-every", str(float(a.time) / 20), "--normal-force", "linear",
                 "--sliding", "lammps", start, "-o", dem])
            rec = [r for r in sjio.State(dem).provenance if r.get("tool") == "dem-friction"][-1]
            verdicts.append(rec["result"]["work"]["verdict"])
            fn = sjio.State(dem).contacts()[1].get("normal_force", np.zeros(0))
            fn = fn[fn > 0]
            if len(fn):
                pooled["dem"].append(fn / fn.mean())
            # The balanced network nearest the DEM forces; where there is none, no balanced reading.
            p = subprocess.run(["force-balance", "--mu", a.mu, "--guess", "file", "--witness-rounds", "1000",
                                "--time-limit", "120", dem, "-o", bal], stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True)
            if p.returncode == 0:
                fr = json.loads(p.stderr.strip().splitlines()[-1])
                if fr["work"]["witnesses_found"]:
                    found += 1
                b = sjio.State(bal).contacts()[1].get("balance_normal_force", np.zeros(0))
                b = b[b > 1e-9]
                if len(b):
                    pooled["balanced"].append(b / b.mean())
                rec = [r for r in sjio.State(bal).provenance if r.get("tool") == "force-balance"][-1]
                w = rec["result"]["frame"].get("witness") or {}
                rounds.append(w.get("rounds", 0))
            seconds += time.time() - t0
        for reading, xs in pooled.items():
            x = np.concatenate(xs) if xs else np.zeros(0)
            mode, p0, tail = force_stats.shape(x)
            rows.append({"phi": phi, "zeta_n": a.zeta_n, "mu": a.mu, "time": a.time, "reading": reading,
                         "seeds": len(verdicts), "dem_jammed": verdicts.count("jammed"),
                         "witness_found": found, "configurations": len(xs), "contacts": len(x),
                         "mode": "%.4g" % mode, "p0_over_peak": "%.4g" % p0, "tail_above_2": "%.4g" % tail,
                         "witness_rounds": " ".join(map(str, rounds)), "seconds": "%.1f" % seconds})
        print(rows[-2], rows[-1], file=sys.stderr)

with open(a.out, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
