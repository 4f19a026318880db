#!/usr/bin/python3
"""Fig. 3b: distribution of contact forces normalised by their mean, P(f/<f>), per density,
in steady state: the sheared states refined with the strain step params.dgamma (the paper:
5e-12), then diameters scaled by 1 + tol and minimised (aqs-shear --contacts TOL), so every
contact neighbour bears a force (/connectivity/contact_data/force). <f> is the mean over the
contacts of each configuration; the histogram pools the seeds. (a) log-log with logarithmic
bins, (b) linear; a density with fewer than MIN_CONTACTS
force-bearing contacts is listed, not drawn. Also writes the histograms (output.csv)."""
import csv
import os
import sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sjio

if getattr(snakemake, "log", None):   # warnings and tracebacks into the rule's log file
    sys.stderr = open(snakemake.log[0], "w")

phis, seeds = snakemake.params.phis, snakemake.params.seeds
LOG_EDGES = np.logspace(-4, 1.5, 34)
LIN_EDGES = np.linspace(0, 5, 41)
MIN_CONTACTS = 20


def tex(dg):
    m, e = dg.split("e") if "e" in dg else (dg, None)
    return m if e is None else r"%s \times 10^{%d}" % (m, int(e))


rows = []
fig, ax = plt.subplots(1, 2, figsize=(9, 3.7))
for i, phi in enumerate(phis):
    fs, confs, contacts = [], 0, 0
    paths = sjio.select(snakemake.input, phi=phi)   # by the phi~ of each path, not by position
    assert len(paths) == seeds, (phi, paths)
    for path in paths:
        f = sjio.State(path).contacts()[1].get("force", np.zeros(0))
        f = f[f > 0]
        confs += 1
        contacts += len(f)
        if len(f):
            fs.append(f / f.mean())
    x = np.concatenate(fs) if fs else np.zeros(0)
    label = r"$\phi = %s$ (%d contacts)" % (phi, contacts)
    for kind, edges in (("log", LOG_EDGES), ("linear", LIN_EDGES)):
        p, _ = np.histogram(x, bins=edges, density=False)
        p = p / (len(x) * np.diff(edges)) if len(x) else np.zeros(len(edges) - 1)
        mid = np.sqrt(edges[1:] * edges[:-1]) if kind == "log" else 0.5 * (edges[1:] + edges[:-1])
        rows += [[phi, kind, "%.6g" % a, "%.6g" % b, "%.6g" % m, "%.6g" % q, confs, contacts]
                 for a, b, m, q in zip(edges[:-1], edges[1:], mid, p)]
        if len(x) < MIN_CONTACTS:   # a histogram of a handful of forces says nothing: in the CSV only
            if kind == "log":
                ax[0].plot([], [], " ", label=r"$\phi = %s$: %d force-bearing contacts (not drawn)" % (phi, len(x)))
            continue
        if kind == "log":
            ok = p > 0
            ax[0].loglog(mid[ok], p[ok], ".-", color="C%d" % i, ms=4, lw=0.8, label=label)
        else:
            ax[1].plot(mid, p, ".-", color="C%d" % i, ms=4, lw=0.8, label=label)
with open(snakemake.output.csv, "w") as f:
    w = csv.writer(f)
    w.writerow(["phi", "kind", "f_lo", "f_hi", "f_mid", "P", "configurations", "contacts"])
    w.writerows(rows)
for a, t in zip(ax, ["(a) log-log", "(b) linear"]):
    a.set_xlabel(r"$f / \langle f \rangle$"), a.set_ylabel(r"$P(f / \langle f \rangle)$")
    a.set_title(t, fontsize=9)
ax[1].set_xlim(0, 5)
ax[0].legend(frameon=False, fontsize=7.5)
note = "" if snakemake.params.dgamma == snakemake.params.paper_dgamma else \
    " (paper: $%s$; this is a cheaper stand-in)" % tex(snakemake.params.paper_dgamma)
fig.suptitle(r"Fig. 3b: contact forces in steady state, N = %d, %d configurations per density" "\n"
             r"refined with $d\gamma = %s$%s; contacts: diameters $\times (1 + %s)$"
             % (snakemake.params.n, seeds, tex(snakemake.params.dgamma), note, tex("%g" % snakemake.params.tol)), fontsize=8)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
