#!/usr/bin/python3
"""SI Fig. 7: the contact shear stress at the end of the frictional dynamics (mean over the
last tenth, dem-friction's work.criterion) against the applied strain step Delta gamma, one
curve per AQS strain step d_gamma of the steady states (mean over seeds; filled: jammed by
the verdict in every seed, open: not). Once Delta gamma exceeds d_gamma the stress grows
linearly (slope: a shear modulus); below, it sits on the plateau set by the (1 + tol)
compression. Table: results/si_fig7.csv."""
import csv

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import sjio

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file

P = snakemake.params
rows = []
fig, ax = plt.subplots(figsize=(5.5, 4.2))
for dg in P.dgs:
    xs, ys, jam = [], [], []
    for step in P.steps:
        s, j = [], []
        paths = sjio.select(snakemake.input, dgamma=dg, dstep=step)   # by each path's dgamma~ and dstep~
        assert len(paths) == P.seeds, (dg, step, paths)
        for path in paths:
            w = sjio.State(path).record("dem-friction")["result"]["work"]
            s.append(w["criterion"]["stress_final"])
            j.append(w["verdict"] == "jammed")
        rows.append({"dgamma": dg, "strain_step": step, "seeds": P.seeds, "stress_final": np.mean(s),
                     "stress_final_err": np.std(s, ddof=1) / np.sqrt(len(s)) if len(s) > 1 else float("nan"),
                     "jammed_fraction": np.mean(j)})
        xs.append(float(step)), ys.append(abs(np.mean(s))), jam.append(all(j))
    line, = ax.plot(xs, ys, "-", label=r"$d\gamma = %s$" % dg)
    for x, y, k in zip(xs, ys, jam):
        ax.plot(x, y, "o", color=line.get_color(), mfc=line.get_color() if k else "none")
    ax.axvline(float(dg), color=line.get_color(), lw=0.5, ls=":")
ax.set_xscale("log"), ax.set_yscale("log")
ax.set_xlabel(r"applied strain step $\Delta\gamma$"), ax.set_ylabel(r"final $|\sigma_{xz}|$ (contacts)")
ax.set_title(r"SI Fig. 7: $\phi = %s$, $\mu = %s$, $\zeta_n = %s$, N = %s, %d seeds" % (P.phi, P.mu, P.damping, P.n, P.seeds),
             fontsize=9)
ax.legend(frameon=False, fontsize=8)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
with open(snakemake.output.csv, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
