#!/usr/bin/python3
"""Fig. 2 (a-d): steady-state structure across densities: (a) g(r) near contact against
r - sigma on log axes (log bins), (b) the second peak of g(r), (c) the distribution P(Z)
of contact numbers, (d) the distribution of exact free volumes P(v_f) (log bins, to show
the power-law tail; soft overlaps removed by freevol's recorded diameter shrink), with the
tail's fit line over the fixed window of scripts/powerlaw.py and its exponent in the legend."""
import csv
import json
import math

nan = float("nan")

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import powerlaw
import sjio

num = sjio.none_to_nan

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file

fig, ax = plt.subplots(1, 4, figsize=(14, 3.4))
# The nearly jammed reference (the paper's thick green lines): the LS-jammed packings.
ref = json.load(open(snakemake.input.jammed_fabric[0]))["mean"]["phi"]["mean"]
sets = [(phi, sjio.one(snakemake.input.gofr, phi=phi), sjio.one(snakemake.input.fabric, phi=phi),   # by each path's phi~
         sjio.one(snakemake.input.freevol, phi=phi)) for phi in snakemake.params.phis]
sets.append(("LS jammed %.3f" % ref, snakemake.input.jammed_gofr[0], snakemake.input.jammed_fabric[0],
             snakemake.input.jammed_freevol[0]))
for phi, gpath, fpath, vpath in sets:
    kw = dict(color="green", lw=2.5) if phi.startswith("LS") else {}
    rows = [r for r in csv.DictReader(l for l in open(gpath) if not l.startswith("#"))]
    log = [r for r in rows if r["kind"] == "log" and float(r["g"]) > 0]
    lin = [r for r in rows if r["kind"] == "linear"]
    ax[0].loglog([float(r["x"]) for r in log], [float(r["g"]) for r in log], ".-", ms=3, label=phi, **({"lw": 0.8} | kw))
    ax[1].plot([float(r["r"]) for r in lin], [float(r["g"]) for r in lin], label=phi, **({"lw": 1} | kw))
    d = json.load(open(fpath))["mean"]
    zs = sorted(int(k[4:-1]) for k in d if k.startswith("P(Z="))
    ax[2].errorbar(zs, [num(d["P(Z=%d)" % z]["mean"]) for z in zs],
                   yerr=np.nan_to_num([num(d["P(Z=%d)" % z]["stderr"]) for z in zs]),
                   fmt="o-", ms=3, label=phi, **({"lw": 0.8} | kw))
    v = [r for r in csv.DictReader(l for l in open(vpath) if not l.startswith("#")) if float(r["density"]) > 0]
    fit = powerlaw.tail_exponent(v)
    line = ax[3].loglog([float(r["v"]) for r in v], [float(r["density"]) for r in v], ".-", ms=3,
                        label="%s: %.2f(%d)" % (phi, fit.exponent, round(100 * fit.error)) if fit.bins >= 3 else phi,
                        **({"lw": 0.8} | kw))[0]
    if fit.bins >= 3:   # the fit line, over its window, through the weighted centre of the bins
        inside = [r for r in v if fit.v_lo <= float(r["v"]) <= fit.v_hi]
        x0 = float(np.median([float(r["v"]) for r in inside]))
        y0 = float(np.exp(np.interp(np.log(x0), [np.log(float(r["v"])) for r in inside],
                                    [np.log(float(r["density"])) for r in inside])))
        xs = np.array([fit.v_lo, fit.v_hi])
        ax[3].loglog(xs, y0 * (xs / x0) ** -fit.exponent, ":", color=line.get_color(), lw=1)
ax[0].set_xlabel(r"$r/\sigma - 1$"), ax[0].set_ylabel(r"$g(r)$"), ax[0].set_title("(a) near contact", fontsize=9)
ax[1].set_xlim(1.5, 2.3), ax[1].set_ylim(0, 2.5)
ax[1].set_xlabel(r"$r/\sigma$"), ax[1].set_ylabel(r"$g(r)$"), ax[1].set_title("(b) second peak", fontsize=9)
ax[2].set_xlabel(r"$Z$"), ax[2].set_ylabel(r"$P(Z)$"), ax[2].set_title(r"(c) contacts, $r < \sigma + 10^{-5}$", fontsize=9)
ax[2].legend(title=r"$\phi$", frameon=False, fontsize=7, loc="upper left")
ax[3].set_xlabel(r"$v_f / \sigma^3$"), ax[3].set_ylabel(r"$P(v_f)$")
ax[3].set_title(r"(d) free volumes; $P \sim v_f^{-\alpha}$ fitted on $[10^{%d}, 10^{%d}]$"
                % (round(math.log10(powerlaw.V_LO)), round(math.log10(powerlaw.V_HI))), fontsize=8)
ax[3].legend(title=r"$\phi$: $\alpha$", frameon=False, fontsize=6)
fig.suptitle("Steady-state AQS packings, N = %d, %d seeds x steady snapshots per density; green: LS jammed, %d packings"
             % (snakemake.params.n, snakemake.params.seeds, snakemake.params.seeds), fontsize=9)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
