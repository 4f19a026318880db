#!/usr/bin/python3
"""Fig. 4 (d) in numbers: the fabric anisotropy of the steady states (SS, the DEM's 1e-5 starts)
and of the DEM final states (SJ where jammed) per density, damping and mu, from a run directory's
fabric analyses (results/analysis/n~N/phi~P/dgamma~1e-5/mu~M/damping~Z/fabric.json; mu~0 damping~0
is SS). Prints CSV: phi, mu, zeta_n, anisotropy, its standard error, configurations.
Usage: /usr/bin/python3 bench/fig4d_anisotropy.py RUN [N=2000] > validation/n2000/fig4d_anisotropy.csv"""
import glob
import json
import os
import re
import sys

run, n = sys.argv[1], (sys.argv[2] if len(sys.argv) > 2 else "2000")
print("phi,mu,zeta_n,anisotropy,anisotropy_err,configurations")
rows = []
for path in glob.glob(os.path.join(run, "results/analysis/n~%s/phi~*/dgamma~1e-5/mu~*/damping~*/fabric.json" % n)):
    phi, mu, z = re.search(r"phi~([0-9.]+)/dgamma~1e-5/mu~([0-9.]+)/damping~([0-9.]+)/", path).groups()
    d = json.load(open(path))
    a = d["mean"]["anisotropy"]
    rows.append((float(phi), float(mu), float(z), phi, mu, z, a["mean"], a["stderr"], d.get("samples")))
for r in sorted(rows):
    print("%s,%s,%s,%.4f,%.4f,%s" % r[3:])
