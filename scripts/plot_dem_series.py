#!/usr/bin/python3
"""SI Figs. 3-5: contact shear stress and Z against time after the strain step, one curve per
friction coefficient (mean over seeds), at one density and normal damping (dem.series). Curves
that coincide (e.g. mu = 10 and 100 above threshold, where friction is never fully mobilised)
are told apart by line style and marker, so none hides another."""

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import sjio

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file

P = snakemake.params
fig, ax = plt.subplots(1, 2, figsize=(10, 4))
STYLES = ["-", "--", "-.", ":"]
MARKERS = ["o", "s", "^", "v", "D", "x"]
for i, mu in enumerate(P.mus):
    series = []
    paths = sjio.select(snakemake.input, mu=mu, phi=P.phi, damping=P.damping)   # by each path's mu~, phi~, damping~
    assert len(paths) == P.seeds, (mu, paths)
    for path in paths:
        st = sjio.State(path)
        series.append({k: st.series(k)[1:] for k in ["shear_stress_contact", "contact_number"]})
    # The seeds' rows need not fall at the same times: the default time step follows each
    # state's largest coordination, and the rows every --record-every round to whole steps (200
    # or 202 rows to T = 200). The mean is taken on the first seed's times.
    t = np.asarray(series[0]["contact_number"][0])
    for a, k in zip(ax, ["shear_stress_contact", "contact_number"]):
        a.plot(t, np.mean([np.interp(t, s[k][0], s[k][1]) for s in series], axis=0), ls=STYLES[i % len(STYLES)],
               marker=MARKERS[i % len(MARKERS)], markevery=max(1, len(t) // 12), ms=4, mfc="none",
               label=r"$\mu = %s$" % mu)
ax[0].set_ylabel(r"$\sigma_{xz}$ (contacts)"), ax[1].set_ylabel(r"$Z$")
for a in ax:
    a.set_xlabel(r"time (units $m = \sigma = 1$, $k_n = 2$)")
    a.set_xscale("symlog", linthresh=1)
ax[0].set_yscale("symlog", linthresh=1e-8)
ax[1].legend(frameon=False, fontsize=8)
fig.suptitle(r"DEM after a strain step: $\phi = %s$, $\zeta_n = %s$, N = %s, %d seeds" % (P.phi, P.damping, P.n, P.seeds),
             fontsize=10)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
