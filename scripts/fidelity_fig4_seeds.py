#!/usr/bin/python3
"""Fig. 4 with up to 10 configurations per point at N = 2000 (issue 26.3), T = 200: the fraction
jammed per (phi, zeta_n, mu) by both verdicts, from the rows of bench/fig4-static-verdict.sh on
the committed states (validation/n2000/states):
  fig4_time.tsv          seed 1, mu 10 (its T = 200 rows)
  fig4_time_seeds23.tsv  seeds 2-3, mu 10
  fig4_seeds.tsv         seeds 1-3 at mu 100, seeds 4-10 at mu 10 and 100
  fig4_redecided.tsv     the static verdicts left undecided above, decided again with the
                         infeasibility certificate (bench/fig4_redecide.py)
A (phi, seed, zeta_n, mu) run twice keeps its last row. Verdicts: clock (dem-friction: stress and
Z over the last tenth of the run) and static (force-balance on the final state at the run's mu;
timeout / undecided = not decided). Writes validation/n2000/fig4_seeds.csv (per point: seeds,
jammed by each rule, undecided, the decided runs where the two disagree, the fractions with 95 %
Wilson intervals) and validation/n2000/figures/fig4_seeds.png (fraction jammed against phi per
damping and mu, Wilson bars; the paper's lower limits marked); prints the lowest density at which
at least half the seeds jam, per damping, mu and rule.
Run from the repository root: /usr/bin/python3 scripts/fidelity_fig4_seeds.py"""
import csv
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import sjio  # noqa: E402

D = "validation/n2000"
SOURCES = ["fig4_time.tsv", "fig4_time_seeds23.tsv", "fig4_seeds.tsv", "fig4_redecided.tsv"]
PAPER_LIMIT = {"0": 0.59, "3": 0.58, "30": 0.57}   # main text: jammed above 0.58 (thresholds "for phi >= 0.59") at zeta_n = 0, down to 0.58 and 0.57 at 3 and 30


runs = {}
for name in SOURCES:
    path = os.path.join(D, name)
    if not os.path.exists(path):
        continue
    for r in csv.DictReader(open(path), delimiter="\t"):
        if r["time"] != "200":
            continue
        runs[(r["phi"], r["seed"], r["zeta_n"], r["mu"])] = r   # a later row replaces an earlier one

points = defaultdict(list)
for (phi, seed, z, mu), r in runs.items():
    points[(phi, z, mu)].append(r)
rows = []
for (phi, z, mu), rs in sorted(points.items(), key=lambda kv: (float(kv[0][2]), float(kv[0][1]), float(kv[0][0]))):
    n = len(rs)
    clock = sum(r["dem_verdict"] == "jammed" for r in rs)
    decided = [r for r in rs if r["static_verdict"] in ("feasible", "infeasible")]
    static = sum(r["static_verdict"] == "feasible" for r in rs)
    disagree = sum((r["static_verdict"] == "feasible") != (r["dem_verdict"] == "jammed") for r in decided)
    lo_c, hi_c = sjio.wilson(clock, n, 1.96)
    lo_s, hi_s = sjio.wilson(static, len(decided), 1.96)
    rows.append({"phi": phi, "zeta_n": z, "mu": mu, "seeds": n, "jammed_clock": clock,
                 "clock_fraction": "%.3f" % (clock / n), "clock_lo": "%.3f" % lo_c, "clock_hi": "%.3f" % hi_c,
                 "static_decided": len(decided), "jammed_static": static,
                 "static_fraction": "%.3f" % (static / len(decided)) if decided else "nan",
                 "static_lo": "%.3f" % lo_s, "static_hi": "%.3f" % hi_s,
                 "undecided": n - len(decided), "disagree": disagree,
                 "seeds_list": " ".join(sorted((r["seed"] for r in rs), key=int))})
with open(os.path.join(D, "fig4_seeds.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)

mus = sorted({r["mu"] for r in rows}, key=float)
dampings = sorted({r["zeta_n"] for r in rows}, key=float)
fig, axes = plt.subplots(1, len(mus), figsize=(5 * len(mus), 3.8), squeeze=False)
for a, mu in zip(axes[0], mus):
    for k, z in enumerate(dampings):
        rs = sorted((r for r in rows if r["mu"] == mu and r["zeta_n"] == z), key=lambda r: float(r["phi"]))
        x = [float(r["phi"]) + 0.0012 * (k - 1) for r in rs]
        y = [float(r["clock_fraction"]) for r in rs]
        err = [[yy - float(r["clock_lo"]) for yy, r in zip(y, rs)], [float(r["clock_hi"]) - yy for yy, r in zip(y, rs)]]
        line = a.errorbar(x, y, yerr=err, fmt="o-", capsize=2, ms=4,
                          label=r"$\zeta_n = %s$ (clock; static: $\times$)" % z)[0]
        ys = [float(r["static_fraction"]) for r in rs]
        a.plot(x, ys, "x", color=line.get_color(), ms=7)
        a.axvline(PAPER_LIMIT[z] - 0.0005, color=line.get_color(), ls=":", lw=1)
        for r, xx in zip(rs, x):
            a.annotate("%d" % r["seeds"], (xx, -0.07), fontsize=6, ha="center", color=line.get_color())
    a.axhline(0.5, color="grey", lw=0.5)
    a.set_ylim(-0.1, 1.05)
    a.set_xlabel(r"$\phi$")
    a.set_ylabel("fraction of seeds jammed (95 % Wilson)")
    a.set_title(r"N = 2000, $\mu = %s$, T = 200 (dotted: the paper's lower limit per $\zeta_n$)" % mu, fontsize=8)
    a.legend(fontsize=7, frameon=False, loc="upper left")
fig.suptitle("Fig. 4: fraction jammed per point, up to 10 configurations (numbers: seeds), both verdicts", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(D, "figures", "fig4_seeds.png"), dpi=110)

for mu in mus:
    for z in dampings:
        for rule, key in (("clock", "clock_fraction"), ("static", "static_fraction")):
            rs = [r for r in rows if r["mu"] == mu and r["zeta_n"] == z and r[key] != "nan"]
            jam = sorted((float(r["phi"]) for r in rs if float(r[key]) >= 0.5))
            print("mu %s zeta_n %s %s: lowest density jammed by at least half the seeds: %s (paper %s); seeds per phi: %s"
                  % (mu, z, rule, jam[0] if jam else "none", PAPER_LIMIT[z],
                     ", ".join("%s:%s/%s" % (r["phi"], r["jammed_" + rule], r["seeds"] if rule == "clock" else r["static_decided"])
                               for r in sorted(rs, key=lambda r: float(r["phi"])))))
print("disagreements among decided runs: %d of %d" % (sum(r["disagree"] for r in rows), sum(r["static_decided"] for r in rows)))

# The table of docs/fidelity.md: per phi, for each (mu, zeta_n), jammed / seeds by the clock and
# by the static verdict (undecided: "+u").
print()
print("| phi | " + " | ".join("mu %s, zeta_n %s" % (mu, z) for mu in mus for z in dampings) + " |")
print("|---|" + "---|" * (len(mus) * len(dampings)))
for phi in sorted({r["phi"] for r in rows}, key=float):
    cells = []
    for mu in mus:
        for z in dampings:
            r = [x for x in rows if (x["phi"], x["mu"], x["zeta_n"]) == (phi, mu, z)]
            if not r:
                cells.append("-")
                continue
            r = r[0]
            cells.append("%s/%s (%s/%s%s)" % (r["jammed_clock"], r["seeds"], r["jammed_static"], r["static_decided"],
                                             " +%s u" % r["undecided"] if r["undecided"] else ""))
    print("| %s | %s |" % (phi, " | ".join(cells)))
