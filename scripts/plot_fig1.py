#!/usr/bin/python3
"""Fig. 1 (a-d): evolution with strain gamma at one density (figure1.phi) of (a) g(r) near
contact against r/sigma - 1 (log bins), (b) the second peak of g(r), each curve shifted by 1
for clarity, (c) the contact-number distribution P(Z) (r < sigma + tol), (d) the free-volume
distribution P(v_f); gamma = 0 is the hard-sphere initial state. The nearly jammed reference
(thick green): the LS-jammed packings of rule jammed. Each curve: all seeds at that strain."""
import csv
import json
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import sjio

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file

nan = float("nan")


num = sjio.none_to_nan


def rows(path):
    return list(csv.DictReader(l for l in open(path) if not l.startswith("#")))


def plot_set(ax, gpath, fpath, vpath, shift, style):
    g = rows(gpath)
    log = [r for r in g if r["kind"] == "log" and float(r["g"]) > 0]
    lin = [r for r in g if r["kind"] == "linear"]
    ax[0].loglog([float(r["x"]) for r in log], [float(r["g"]) for r in log], **style)
    ax[1].plot([float(r["r"]) for r in lin], [float(r["g"]) + shift for r in lin], **style)
    d = json.load(open(fpath))["mean"]
    zs = sorted(int(k[4:-1]) for k in d if k.startswith("P(Z="))
    ax[2].plot(zs, [num(d["P(Z=%d)" % z]["mean"]) for z in zs], marker="o", ms=3, **style)
    v = [r for r in rows(vpath) if float(r["density"]) > 0]
    ax[3].loglog([float(r["v"]) for r in v], [float(r["density"]) for r in v], **style)
    return json.load(open(fpath)).get("samples")


fig, ax = plt.subplots(1, 4, figsize=(14, 3.6))
cmap = plt.get_cmap("viridis")
ns = len(snakemake.params.strains)
for i, gamma in enumerate(snakemake.params.strains):
    gp, fp, vp = (sjio.one(paths, gamma=gamma)   # by each path's gamma, not by position
                  for paths in (snakemake.input.gofr, snakemake.input.fabric, snakemake.input.freevol))
    plot_set(ax, gp, fp, vp, i, dict(color=cmap(i / max(1, ns - 1)), lw=1, label=r"$\gamma = %s$" % gamma))
ref = json.load(open(snakemake.input.jammed_fabric[0]))
phij = num(ref["mean"]["phi"]["mean"])
plot_set(ax, snakemake.input.jammed_gofr[0], snakemake.input.jammed_fabric[0], snakemake.input.jammed_freevol[0],
         ns, dict(color="green", lw=2.5, label=r"LS jammed, $\phi = %.3f$" % phij))
ax[0].set_xlabel(r"$r/\sigma - 1$"), ax[0].set_ylabel(r"$g(r)$"), ax[0].set_title("(a) near contact", fontsize=9)
ax[1].set_xlim(1.5, 2.3), ax[1].set_ylim(0, ns + 3)
ax[1].set_xlabel(r"$r/\sigma$"), ax[1].set_ylabel(r"$g(r)$ + shift"), ax[1].set_title("(b) second peak (shifted by 1)", fontsize=9)
ax[2].set_xlabel(r"$Z$"), ax[2].set_ylabel(r"$P(Z)$"), ax[2].set_title(r"(c) contacts, $r < \sigma + 10^{-5}$", fontsize=9)
ax[3].set_xlabel(r"$v_f / \sigma^3$"), ax[3].set_ylabel(r"$P(v_f)$"), ax[3].set_title("(d) free volumes", fontsize=9)
ax[2].legend(frameon=False, fontsize=7)
fig.suptitle(r"AQS shear of hard-sphere states at $\phi = %s$, N = %d, %d configurations per strain"
             % (snakemake.params.phi, snakemake.params.n, snakemake.params.seeds), fontsize=9)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
