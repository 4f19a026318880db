#!/usr/bin/python3
"""Fig. 3d: probability that spheres with Z >= 6 form a cluster wrapping the box, against
phi, one curve per system size, with binomial error bars."""
import csv
from collections import defaultdict
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

curves = defaultdict(list)
for phi, path in zip(snakemake.params.phis, snakemake.input):
    for r in csv.DictReader(l for l in open(path) if not l.startswith("#")):
        curves[int(r["n"])].append((float(phi), float(r["probability"]), float(r["probability_err"]), int(r["configurations"])))
fig, ax = plt.subplots(figsize=(4.5, 3.5))
for n, pts in sorted(curves.items()):
    pts.sort()
    ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], fmt="o-", ms=4,
                label="N = %d (%d configs per point)" % (n, pts[0][3]))
ax.set_xlabel(r"$\phi$"), ax.set_ylabel(r"$P_{perc}$ ($Z \geq 6$)"), ax.set_ylim(-0.05, 1.05)
ax.legend(frameon=False, fontsize=8)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
