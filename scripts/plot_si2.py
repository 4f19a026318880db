#!/usr/bin/python3
"""SI Fig. 2: (a) g(r) near contact against r/sigma - 1 (log bins) for several strain steps
d_gamma at the first refine density: the departure from the power law moves with d_gamma;
(b...) the cumulative neighbour number Z(r) (gofr's z column) against r/sigma - 1 for each
refine density: its plateau is the contact number. Steady states (d_gamma = shear.dgamma)
continued by refine.steps' strain at each d_gamma; one curve: all seeds' final states."""
import csv
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import sjio

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file

phis, dgs = snakemake.params.phis, snakemake.params.dgs


def tex(dg):
    """'5e-7' -> 5 x 10^-7 for the legend."""
    m, e = dg.split("e") if "e" in dg else (dg, None)
    return m if e is None else r"%s \times 10^{%d}" % (m, int(e))


fig, ax = plt.subplots(1, 1 + len(phis), figsize=(4.2 * (1 + len(phis)), 3.6))
for j, phi in enumerate(phis):
    for dg in dgs:
        path = sjio.one(snakemake.input, phi=phi, dg=dg)   # by each path's phi~ and dg~, not by position
        rows = [r for r in csv.DictReader(l for l in open(path) if not l.startswith("#")) if r["kind"] == "log"]
        x = [float(r["x"]) for r in rows]
        if j == 0:
            gx = [(a, float(r["g"])) for a, r in zip(x, rows) if float(r["g"]) > 0]
            ax[0].loglog([a for a, _ in gx], [g for _, g in gx], ".-", ms=3, lw=0.8, label=r"$d\gamma = %s$" % tex(dg))
        ax[1 + j].semilogx(x, [float(r["z"]) for r in rows], ".-", ms=3, lw=0.8, label=r"$d\gamma = %s$" % tex(dg))
    ax[1 + j].axvline(snakemake.params.tol, color="k", ls=":", lw=0.8)
    ax[1 + j].set_xlabel(r"$r/\sigma - 1$"), ax[1 + j].set_ylabel(r"$Z(r)$")
    ax[1 + j].set_title(r"(%s) $Z(r)$, $\phi = %s$" % ("bcdefg"[j], phi), fontsize=9)
ax[0].set_xlabel(r"$r/\sigma - 1$"), ax[0].set_ylabel(r"$g(r)$")
ax[0].set_title(r"(a) $g(r)$, $\phi = %s$" % phis[0], fontsize=9)
ax[0].legend(frameon=False, fontsize=8)
fig.suptitle("Steady states continued with smaller strain steps, N = %d, %d configurations per curve"
             % (snakemake.params.n, snakemake.params.seeds), fontsize=9)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
