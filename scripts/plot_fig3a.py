#!/usr/bin/python3
"""Fig. 3a: mean contact number Z (and Z without rattlers) of the steady states against
phi, beside the paper's Table I and the frictional reference relations we can source:
Song, Wang & Makse, Nature 453, 629 (2008), phi = Z / (Z + 2 sqrt(3)) (from RLP at Z = 4
to RCP at Z = 6); Silbert, Soft Matter 6, 2918 (2010): only its end points (mu = 0:
phi ~ 0.64, Z = 6; mu -> infinity: phi ~ 0.55, Z ~ 4) are drawn. Beside them the frictional
packings of this study, made by Silbert's protocol (isotropic growth under friction,
dem-compress: Fig. 4 (d)'s ISO packings, input `iso`), one point per mu at (phi_J, Z) with Z
counted as for the sheared states (fabric, r < sigma + tol), mean over the seeds."""
import csv
import json

nan = float("nan")

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import sjio

num = sjio.none_to_nan

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file

phi = np.array([float(p) for p in snakemake.params.phis])
d = [json.load(open(sjio.one(snakemake.input.fabric, phi=p))) for p in snakemake.params.phis]   # by each path's phi~
z = np.array([num(x["mean"]["Z"]["mean"]) for x in d])
ze = np.nan_to_num([num(x["mean"]["Z"]["stderr"]) for x in d])
znr = np.array([num(x["mean"]["Z_non_rattler"]["mean"]) for x in d])
znre = np.nan_to_num([num(x["mean"]["Z_non_rattler"]["stderr"]) for x in d])
paper = list(csv.DictReader(l for l in open(snakemake.input.paper) if not l.startswith("#")))
fig, ax = plt.subplots(figsize=(4.8, 3.8))
ax.errorbar(phi, z, yerr=ze, fmt="o", ms=4, label="Z, ours (N = %d)" % snakemake.params.n)
ax.errorbar(phi, znr, yerr=znre, fmt="s", ms=4, label=r"$Z_{NR}$, ours")
ax.plot([float(r["phi"]) for r in paper], [float(r["Z"]) for r in paper], "k+", label="Z, paper Table I")
ax.plot([float(r["phi"]) for r in paper], [float(r["Z_non_rattler"]) for r in paper], "kx", label=r"$Z_{NR}$, paper")
zz = np.linspace(4, 6, 50)
ax.plot(zz / (zz + 2 * np.sqrt(3)), zz, "g--", lw=1, label="Song et al. 2008")
ax.plot([0.64, 0.55], [6, 4], "rv", ms=6, label=r"Silbert 2010, $\mu = 0$ and $\mu \to \infty$")
iso = {}
for path in getattr(snakemake.input, "iso", []):   # by each path's mu~
    m = json.load(open(path))["mean"]
    iso.setdefault(float(sjio.path_parameters(path)["mu"]), []).append((num(m["phi"]["mean"]), num(m["Z"]["mean"])))
if iso:
    mus = sorted(iso)
    pz = np.array([np.mean(iso[m], axis=0) for m in mus])
    ax.plot(pz[:, 0], pz[:, 1], "r^-", ms=5, lw=0.8, label=r"ISO (dem-compress), $\mu$ = " + ", ".join("%g" % m for m in mus))
ax.set_xlabel(r"$\phi$"), ax.set_ylabel(r"$Z$")
ax.legend(frameon=False, fontsize=7)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
