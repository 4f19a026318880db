#!/usr/bin/python3
"""Fig. 3b: distribution of contact forces normalised by their mean, P(f/<f>), per density,
in steady state: the sheared states refined with the strain step params.dgamma (the paper:
5e-12), then diameters scaled by 1 + tol and (aqs-shear --contacts TOL) either minimised
again ("relaxed") or taken as they are ("rescaled", --contact-forces rescaled), one row of
panels per protocol in params.protocols. The paper's Methods ("compressed ... so that all
neighbor pairs identified as contact neighbors have finite contact forces") admit both
readings. A third reading, "balanced" (with a force_balance section, rules/balance.smk): the
network force-balance returns for the contacts r < sigma + tol of the refined state at the
least mu that balances them (the upper end of its bracket, where the balanced networks shrink
to about one: a well-defined network, not one of many), normal forces only. <f> is the mean over the contacts of each configuration; the histogram pools the
seeds. A fourth reading, "dem" (with forces.dem {mu, damping}): the normal forces of the final
states of Fig. 4's DEM runs at that (mu, zeta_n), pooled over the runs dem-friction judges
jammed (an unjammed final state holds collisions, not a force network), at the densities that
dem.phi also has. Left: log-log with logarithmic bins; right: linear. A density with fewer than
MIN_CONTACTS force-bearing contacts is listed, not drawn; one with fewer than FEW is binned by
count (PER_BIN forces a bin), so that a handful of forces does not draw a zig-zag of 0, 1, 2
per bin; the legend gives every density's number of contacts.

Writes the histograms (output.csv) and, per protocol and density, what the paper's sentence
"a peak at finite values above phi = 0.55" can be checked against (output.summary): the
force-bearing Z, the mode of the linear histogram, P near f = 0 over the peak height, and
the weight of the tail f > 2 <f>."""
import csv

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import sjio
from force_stats import LIN_EDGES, MIN_CONTACTS, forces_of, shape

sjio.log_to_rule(snakemake)  # warnings and tracebacks into the rule's log file

phis, seeds = snakemake.params.phis, snakemake.params.seeds
protocols = list(getattr(snakemake.params, "protocols", None) or ["relaxed"])
UNDER = {"relaxed": "/forces/", "rescaled": "/forces_rescaled/", "balanced": "/balance/refine/"}
dem_point = getattr(snakemake.params, "dem_point", None)
if dem_point:
    UNDER["dem"] = "/mu~%s/damping~%s/" % tuple(dem_point)
LOG_EDGES = np.logspace(-4, 1.5, 34)
TITLES = {"relaxed": "relaxed: diameters $\\times (1 + %s)$, minimised again",
          "rescaled": "rescaled: diameters $\\times (1 + %s)$, not minimised",
          "balanced": "balanced: force-balance, $r < \\sigma + %s$, least $\\mu$",
          "dem": "dem: final states of the DEM runs that jam, $\\mu = %s$, $\\zeta_n = %s$"}


def tex(dg):
    m, e = dg.split("e") if "e" in dg else (dg, None)
    return m if e is None else r"%s \times 10^{%d}" % (m, int(e))


FEW = 400          # below this many forces a density's histogram has bins of PER_BIN forces each
PER_BIN = 20


def count_edges(x, kind):
    """Bin edges holding PER_BIN forces each (quantiles of x), spanning all of x; for the log
    panel from the smallest positive force."""
    x = np.sort(x[x > 0]) if kind == "log" else np.sort(x)
    k = max(2, len(x) // PER_BIN)
    edges = np.quantile(x, np.linspace(0, 1, k + 1))
    edges[0], edges[-1] = (x[0] * 0.999 if kind == "log" else 0.0), x[-1] * 1.001
    return np.unique(edges)


def dem_verdict(path):
    """dem-friction's verdict on its own run (the file's last dem-friction record)."""
    rec = [r for r in sjio.State(path).provenance if r.get("tool") == "dem-friction"][-1]
    return rec["result"]["work"]["verdict"]


rows, summary = [], []
fig, axes = plt.subplots(len(protocols), 2, figsize=(9, 3.4 * len(protocols)), squeeze=False)
for r, how in enumerate(protocols):
    ax = axes[r]
    chosen = [p for p in snakemake.input if UNDER[how] in p]
    for i, phi in enumerate(phis):
        paths = sjio.select(chosen, phi=phi)   # by the phi~ of each path, not by position
        runs = len(paths)
        if how == "dem":
            if not paths:   # dem.phi has no run at this density
                ax[0].plot([], [], " ", label=r"$\phi = %s$: no DEM run" % phi)
                continue
            assert runs == snakemake.params.dem_seeds, (how, phi, paths)
            paths = [p for p in paths if dem_verdict(p) == "jammed"]
        else:
            assert runs == seeds, (how, phi, paths)
        x, confs, contacts, spheres = forces_of(paths)
        mode, p0, tail = shape(x)
        summary.append([how, phi, confs, contacts, "%.4f" % (2.0 * contacts / spheres) if spheres else "nan",
                        "%.4g" % mode, "%.4g" % p0, "%.4g" % tail, runs])
        label = r"$\phi = %s$ (%d contacts%s)" % (phi, contacts, ", %d of %d runs" % (confs, runs) if how == "dem" else "")
        for kind, edges in (("log", LOG_EDGES), ("linear", LIN_EDGES)):
            if MIN_CONTACTS <= len(x) < FEW:   # few forces: bins of equal count, not a zig-zag of 0, 1, 2
                edges = count_edges(x, kind)
            p, _ = np.histogram(x, bins=edges, density=False)
            p = p / (len(x) * np.diff(edges)) if len(x) else np.zeros(len(edges) - 1)
            mid = np.sqrt(edges[1:] * edges[:-1]) if kind == "log" else 0.5 * (edges[1:] + edges[:-1])
            rows += [[how, phi, kind, "%.6g" % a, "%.6g" % b, "%.6g" % m, "%.6g" % q, confs, contacts]
                     for a, b, m, q in zip(edges[:-1], edges[1:], mid, p)]
            if len(x) < MIN_CONTACTS:   # a histogram of a handful of forces says nothing: in the CSV only
                if kind == "log":
                    ax[0].plot([], [], " ", label=r"$\phi = %s$: %d force-bearing contacts (not drawn)" % (phi, len(x)))
                continue
            if kind == "log":
                ok = p > 0
                ax[0].loglog(mid[ok], p[ok], ".-", color="C%d" % i, ms=4, lw=0.8, label=label)
            else:
                ax[1].plot(mid, p, ".-", color="C%d" % i, ms=4, lw=0.8, label=label)
    for a, t in zip(ax, ["(%s) log-log" % "abcdefgh"[2 * r], "(%s) linear" % "abcdefgh"[2 * r + 1]]):
        a.set_xlabel(r"$f / \langle f \rangle$"), a.set_ylabel(r"$P(f / \langle f \rangle)$")
        what = TITLES[how] % (tuple(dem_point) if how == "dem" else tex("%g" % snakemake.params.tol))
        a.set_title("%s; %s" % (t, what), fontsize=8)
    ax[1].set_xlim(0, 5)
    ax[0].legend(frameon=False, fontsize=7)
with open(snakemake.output.csv, "w") as f:
    w = csv.writer(f)
    w.writerow(["forces", "phi", "kind", "f_lo", "f_hi", "f_mid", "P", "configurations", "contacts"])
    w.writerows(rows)
if getattr(snakemake.output, "summary", None):
    with open(snakemake.output.summary, "w") as f:
        w = csv.writer(f)
        w.writerow(["forces", "phi", "configurations", "contacts", "z_force_bearing", "mode",
                    "p_first_bin_over_peak", "tail_above_2", "runs"])
        w.writerows(summary)
note = "" if snakemake.params.dgamma == snakemake.params.paper_dgamma else \
    " (paper: $%s$; this is a cheaper stand-in)" % tex(snakemake.params.paper_dgamma)
fig.suptitle(r"Fig. 3b: contact forces in steady state, N = %d, %d configurations per density, "
             r"refined with $d\gamma = %s$%s" % (snakemake.params.n, seeds, tex(snakemake.params.dgamma), note),
             fontsize=8)
fig.tight_layout()
fig.savefig(snakemake.output.png, dpi=150)
fig.savefig(snakemake.output.pdf)
