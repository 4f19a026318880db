#!/usr/bin/python3
"""Fig. 3c: LS jamming density phi_J of the sheared steady states against their initial
(shear) density, one curve per compression rate ("CR"), mean +- standard error over seeds.
Each point: the final frame of a sheared state, overlaps removed by the smallest diameter
shrink (ls-compress --shrink-overlaps), then LS growth at the rate until jammed (Methods).
Also writes the table behind the figure (CSV)."""
import csv

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import sjio

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file
rates, phis = snakemake.params.rates, snakemake.params.phis
table = []
for rate in rates:
    for phi in phis:
        vals = []
        for path in sjio.select(snakemake.input, rate=rate, phi=phi):   # (rate, phi) from each path
            vals.append(float(sjio.State(path).series("phi")[2][-1]))
        v = np.array(vals)
        err = v.std(ddof=1) / np.sqrt(len(v)) if len(v) > 1 else float("nan")
        table.append({"rate": rate, "phi": phi, "phi_jammed": v.mean(), "phi_jammed_err": err,
                      "configurations": len(v), "n": snakemake.params.n})

with open(snakemake.output.csv, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(table[0]))
    w.writeheader()
    w.writerows(table)

fig, ax = plt.subplots(figsize=(4.6, 3.6))
for rate in rates:
    rows = [r for r in table if r["rate"] == rate]
    ax.errorbar([float(r["phi"]) for r in rows], [r["phi_jammed"] for r in rows],
                yerr=np.nan_to_num([r["phi_jammed_err"] for r in rows]), fmt="o-", ms=4, capsize=2,
                label="CR = %s" % rate)
lo, hi = min(float(p) for p in phis), max(float(p) for p in phis)
ax.plot([lo, hi], [lo, hi], "k:", lw=0.8, label=r"$\phi_J = \phi$")
ax.set_xlabel(r"$\phi$ (sheared steady state)"), ax.set_ylabel(r"$\phi_J$ (LS jammed)")
ax.set_title("N = %d, %s configurations per point" % (snakemake.params.n, "/".join(sorted({str(r["configurations"]) for r in table}))), fontsize=9)
ax.legend(frameon=False, fontsize=8)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
