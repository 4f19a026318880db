#!/usr/bin/python3
"""Figure: reduced pressure of the MC initial states against Carnahan-Starling."""
import csv
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import sjio

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file

rows = list(csv.DictReader(open(snakemake.input[0])))
phi = np.array([float(r["phi"]) for r in rows])
p = np.array([float(r["reduced_pressure"]) for r in rows])
e = np.array([float(r["error"]) for r in rows])
n = rows[0]["configurations"] if rows else "?"
x = np.linspace(0.01, 0.56, 200)
fig, ax = plt.subplots(figsize=(4.5, 3.5))
ax.plot(x, (1 + x + x**2 - x**3) / (1 - x) ** 3, "k-", lw=1, label="Carnahan-Starling")
ax.errorbar(phi, p, yerr=np.nan_to_num(e), fmt="o", ms=4, label=f"gen-hs MC ({n} seeds)")
ax.set_xlabel(r"$\phi$")
ax.set_ylabel(r"$P/\rho k_BT$")
ax.set_yscale("log")
ax.legend(frameon=False)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
