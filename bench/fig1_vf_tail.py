#!/usr/bin/python3
"""Fig. 1 (d)'s claim in numbers (docs/fidelity.md row 8): "the power law tail in f(V_f)
develops around the same strain value for which [the] contact neighbour distribution develops
a peak at a non zero value of Z". Read off a run directory's Fig. 1 analyses
(results/strain/n~N/phi~PHI/gamma~G/{freevol.csv,fabric.json}: the AQS run from the hard-sphere
state, one snapshot per seed at each of the figure's strains), per strain:
  P_Z0, Z_mode          fabric's P(Z = 0) and most probable Z (r < sigma + 1e-5)
  tail_fraction         the fraction of spheres with v_f below V_TAIL = 1e-9 sigma^3, two decades
                        below the smallest free volume of the hard-sphere fluid at 0.58 (1e-7)
                        (error: the bins' standard errors over samples, in quadrature)
  v_min                 the smallest populated bin's centre
  alpha, alpha_err      the power-law exponent P ~ v_f^-alpha over the steady state's window
                        1e-14 ... 1e-4 sigma^3 (scripts/powerlaw.py, as freevol_tail.csv), with
  bins, chi2_reduced    the populated bins in that window and the fit's reduced chi-square
Usage: /usr/bin/python3 bench/fig1_vf_tail.py RUN [N=2000] [PHI=0.58] > validation/n2000/fig1_vf_tail.csv"""
import csv
import glob
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import powerlaw  # noqa: E402

V_TAIL = 1e-9
run = sys.argv[1]
n = sys.argv[2] if len(sys.argv) > 2 else "2000"
phi = sys.argv[3] if len(sys.argv) > 3 else "0.58"

dirs = glob.glob(os.path.join(run, "results", "strain", "n~" + n, "phi~" + phi, "gamma~*"))
dirs = sorted((d for d in dirs if os.path.exists(os.path.join(d, "freevol.csv"))),
              key=lambda d: float(re.search(r"gamma~([^/]+)$", d).group(1)))
if not dirs:
    sys.exit("fig1_vf_tail: no results/strain/n~%s/phi~%s/gamma~*/freevol.csv under %s" % (n, phi, run))
out = csv.writer(sys.stdout, lineterminator="\n")
out.writerow(["phi", "gamma", "samples", "P_Z0", "Z_mode", "tail_fraction", "tail_fraction_err", "v_min", "alpha",
              "alpha_err", "bins", "chi2_reduced"])
for d in dirs:
    lines = open(os.path.join(d, "freevol.csv")).read().splitlines()
    head = json.loads(lines[1][2:])
    bins = list(csv.DictReader(l for l in lines if not l.startswith("#")))
    frac = sum(float(b["density"]) * (float(b["v_hi"]) - float(b["v_lo"])) for b in bins if float(b["v_hi"]) <= V_TAIL)
    err = math.sqrt(sum((float(b["density_err"]) * (float(b["v_hi"]) - float(b["v_lo"]))) ** 2
                        for b in bins if float(b["v_hi"]) <= V_TAIL))
    v_min = min(float(b["v"]) for b in bins if float(b["density"]) > 0)
    fit = powerlaw.tail_exponent(bins)
    fab = json.load(open(os.path.join(d, "fabric.json")))["mean"]
    pz = {int(k[4:-1]): v["mean"] for k, v in fab.items() if k.startswith("P(Z=")}
    g = re.search(r"gamma~([^/]+)$", d).group(1)
    out.writerow([phi, g, head["samples"], "%.4g" % pz[0], max(pz, key=pz.get), "%.4g" % frac, "%.2g" % err,
                  "%.3g" % v_min, "%.4g" % fit.exponent, "%.2g" % fit.error, fit.bins, "%.3g" % fit.chi2_reduced])
