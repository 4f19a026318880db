#!/usr/bin/python3
"""SI Fig. 1: (a) geometric contact number Z and (b) shear stress before minimisation
against strain, per density, averaged over seeds."""
import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

phis, seeds = snakemake.params.phis, snakemake.params.seeds
files = iter(snakemake.input)
fig, (a, b) = plt.subplots(1, 2, figsize=(8, 3.4))
for phi in phis:
    z, s = [], []
    for _ in range(seeds):
        with h5py.File(next(files), "r") as f:
            o = f["observables"]
            strain = o["contact_number_geometric/time"][:]
            z.append(o["contact_number_geometric/value"][:])
            s.append(o["shear_stress_before/value"][:])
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
