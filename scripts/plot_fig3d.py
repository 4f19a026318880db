#!/usr/bin/python3
"""Fig. 3d (params.rule = z6): probability that spheres with Z >= 6 form a cluster wrapping
the box, against phi, one curve per system size N, with Wilson score intervals (one standard
error, n = the point's configurations: nonzero at P = 0 and 1, unlike the binomial error; the
snapshots of one run are correlated, so even these are too narrow: docs/fidelity.md, "Errors with
the run as the unit"). SI Fig. 6
(params.rule = stable4): the same for spheres with Z >= D + 1 = 4 whose contacts are not all
in one half space. Where the curves of the smallest and largest N cross (linear
interpolation of their difference), a dotted line marks the threshold estimate. Also writes
the table behind the figure (output.csv: n, phi, probability, error, configurations, and the
Wilson interval)."""
import csv
from collections import defaultdict
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

from sjio import path_parameters  # noqa: E402
import sjio

RULE = {"z6": r"$Z \geq 6$", "stable4": r"$Z \geq 4$, not in a half space"}[snakemake.params.rule]
sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file
curves = defaultdict(list)
for path in snakemake.input:   # each table's (n, phi) from its path: the input order does not matter
    pt = path_parameters(path)
    for r in csv.DictReader(l for l in open(path) if not l.startswith("#")):
        curves[int(pt["n"])].append((float(pt["phi"]), float(r["probability"]), float(r["probability_err"]),
                                     int(r["configurations"])))


with open(snakemake.output.csv, "w") as f:
    w = csv.writer(f)
    w.writerow(["rule", "n", "phi", "probability", "probability_err", "configurations", "wilson_lo", "wilson_hi"])
    for n, pts in sorted(curves.items()):
        for p in sorted(pts):
            lo, hi = sjio.wilson(p[1] * p[3], p[3])
            w.writerow([snakemake.params.rule, n, "%g" % p[0], "%.6g" % p[1], "%.6g" % p[2], p[3], "%.4g" % lo, "%.4g" % hi])


def crossing(a, b):
    """First phi where P_a - P_b changes sign, by linear interpolation (None if they do not cross)."""
    pa, pb = dict((p[0], p[1]) for p in a), dict((p[0], p[1]) for p in b)
    xs = sorted(set(pa) & set(pb))
    d = [pa[x] - pb[x] for x in xs]
    for i in range(len(xs) - 1):
        if d[i] != 0 and d[i] * d[i + 1] < 0:
            return xs[i] + (xs[i + 1] - xs[i]) * d[i] / (d[i] - d[i + 1])
    return None


fig, ax = plt.subplots(figsize=(4.8, 3.7))
for n, pts in sorted(curves.items()):
    pts.sort()
    confs = sorted(set(p[3] for p in pts))
    iv = [sjio.wilson(p[1] * p[3], p[3]) for p in pts]
    ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[[p[1] - lo for p, (lo, _) in zip(pts, iv)],
                                                               [hi - p[1] for p, (_, hi) in zip(pts, iv)]],
                fmt="o-", ms=4, capsize=2,
                label="N = %d (%s configs per point)" % (n, "/".join(map(str, confs))))
title = "%s: percolation of %s" % (snakemake.params.panel, RULE)
if len(curves) > 1:
    ns = sorted(curves)
    x = crossing(curves[ns[0]], curves[ns[-1]])
    if x is not None:
        ax.axvline(x, color="k", ls=":", lw=0.8)
        title += "\n" + r"N = %d and %d cross at $\phi \approx %.3f$" % (ns[0], ns[-1], x)
ax.set_xlabel(r"$\phi$"), ax.set_ylabel(r"$P_{perc}$ (%s)" % RULE), ax.set_ylim(-0.05, 1.05)
ax.set_title(title, fontsize=7.5)
ax.legend(frameon=False, fontsize=7.5)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
