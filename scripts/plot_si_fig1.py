#!/usr/bin/python3
"""SI Fig. 1: (a) geometric contact number Z and (b) shear stress before minimisation
against strain, per density, averaged over seeds."""

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import sjio

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file

phis, seeds = snakemake.params.phis, snakemake.params.seeds
fig, (a, b) = plt.subplots(1, 2, figsize=(8, 3.4))
for phi in phis:
    z, s = [], []
    paths = sjio.select(snakemake.input, phi=phi)   # by the phi~ of each path, not by position
    assert len(paths) == seeds, (phi, paths)
    for path in paths:
        st = sjio.State(path)
        _, strain, zv = st.series("contact_number_geometric")   # aqs-shear: time is the strain
        z.append(zv)
        s.append(st.series("shear_stress_before")[2])
    m = min(map(len, z))
    stride = max(1, m // 400)  # enough points to draw
    a.plot(strain[:m:stride], np.mean([x[:m] for x in z], axis=0)[::stride], lw=1, label=r"$\phi$ = " + phi)
    b.plot(strain[:m:stride], np.mean([x[:m] for x in s], axis=0)[::stride], lw=1)
a.set_xlabel(r"$\gamma$"), a.set_ylabel(r"$Z$ ($r < \sigma + 10^{-5}$)")
b.set_xlabel(r"$\gamma$"), b.set_ylabel(r"$\sigma_{xz}$ before minimisation"), b.set_yscale("log")
a.legend(frameon=False, fontsize=8)
fig.suptitle("AQS, N = %d, %d seeds each" % (snakemake.params.n, seeds), fontsize=9)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
