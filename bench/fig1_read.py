#!/usr/bin/python3
"""Figs. 1 and 2 at N = 2000 in numbers (issue 28: the claims of rows 3, 5-8 and 11 of
docs/fidelity.md), read off a run directory's analysis files:
  strain rows   results/strain/n~N/phi~PHI/gamma~G/{gofr.csv,fabric.json} (Fig. 1: the AQS run
                from the hard-sphere state, snapshots at the figure's strains, all seeds pooled)
  density rows  results/analysis/n~N/phi~P/dgamma~5e-5/mu~0/damping~0/{gofr.csv,fabric.json}
                (Fig. 2: the steady states, 11 snapshots per seed)
Columns: Z and P(Z = 0) and the most probable Z (fabric, r < sigma + 1e-5); g(r) near contact
in the log bins containing x = r/sigma - 1 = 1e-6 and 1e-4; the second peak's two features in
the 0.01-wide linear bins of gofr: g just below 2 sigma over g just above (the step at 2 sigma),
and g in the bin containing sqrt(3) sigma over the mean of the bins 0.03 either side (the cusp
at sqrt 3; 1 = no feature).
Usage: /usr/bin/python3 bench/fig1_read.py RUN [N=2000] [PHI=0.58] > validation/n2000/fig1_read.csv"""
import csv
import glob
import json
import math
import os
import sys

run = sys.argv[1]
n = sys.argv[2] if len(sys.argv) > 2 else "2000"
phi = sys.argv[3] if len(sys.argv) > 3 else "0.58"


def gofr(path):
    rows = [r for r in csv.DictReader(l for l in open(path) if not l.startswith("#"))]
    log = [(float(r["r_lo"]) - 1, float(r["r_hi"]) - 1, float(r["g"])) for r in rows if r["kind"] == "log"]
    lin = [(float(r["r_lo"]), float(r["r_hi"]), float(r["g"])) for r in rows if r["kind"] == "linear"]

    def at(table, x):
        return next((g for lo, hi, g in table if lo <= x < hi), float("nan"))

    s3 = math.sqrt(3)
    return {"g_x1e-6": at(log, 1e-6), "g_x1e-4": at(log, 1e-4),
            "g_step_at_2": at(lin, 1.995) / at(lin, 2.005),
            "g_cusp_at_sqrt3": at(lin, s3) / (0.5 * (at(lin, s3 - 0.03) + at(lin, s3 + 0.03)))}


def fabric(path):
    d = json.load(open(path))
    m = d["mean"]
    p = {int(k[4:-1]): m[k]["mean"] for k in m if k.startswith("P(Z=")}
    return {"configurations": d.get("samples"), "Z": m["Z"]["mean"], "P_Z0": p.get(0, float("nan")),
            "Z_mode": max(p, key=p.get)}


out = []
for d in sorted(glob.glob(os.path.join(run, "results/strain/n~%s/phi~%s/gamma~*" % (n, phi))),
                key=lambda p: float(p.rsplit("~", 1)[1])):
    out.append(dict(kind="strain", phi=phi, gamma=d.rsplit("~", 1)[1], **fabric(d + "/fabric.json"), **gofr(d + "/gofr.csv")))
for d in sorted(glob.glob(os.path.join(run, "results/analysis/n~%s/phi~*/dgamma~5e-5/mu~0/damping~0" % n)),
                key=lambda p: float(p.split("phi~")[1].split("/")[0])):
    if os.path.exists(d + "/gofr.csv") and os.path.exists(d + "/fabric.json"):
        out.append(dict(kind="density", phi=d.split("phi~")[1].split("/")[0], gamma="steady",
                        **fabric(d + "/fabric.json"), **gofr(d + "/gofr.csv")))
w = csv.DictWriter(sys.stdout, fieldnames=list(out[0]))
w.writeheader()
for r in out:
    w.writerow({k: ("%.4g" % v if isinstance(v, float) else v) for k, v in r.items()})
