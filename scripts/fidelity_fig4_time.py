#!/usr/bin/python3
"""Fig. 4's verdict against observation time at N = 2000 (issue 26), from the rows of
bench/fig4-static-verdict.sh run on the committed states (validation/n2000/fig4_time.tsv, with
the rows of fig4_redecided.tsv in place of the undecided ones it decides again):
writes validation/n2000/fig4_time.csv (the issue's columns first: phi, zeta_n, mu, seed, T,
stress_ratio, z_ratio, surviving_fraction, kinetic_per_sphere, verdict; then the static
verdict, the run times, and whether force-balance's witness from the DEM forces decided it) and validation/n2000/figures/fig4_time.png: per damping, the
stress ratio and the Z ratio of each density against T, filled where dem-friction's rule says
jammed. Prints, per (phi, zeta_n), whether the verdict changes between the T values.
Run from the repository root: /usr/bin/python3 scripts/fidelity_fig4_time.py"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

src = sys.argv[1] if len(sys.argv) > 1 else "validation/n2000/fig4_time.tsv"
rows = list(csv.DictReader(open(src), delimiter="\t"))
# The static verdicts left undecided there and decided again since (bench/fig4_redecide.py).
REDECIDED = "validation/n2000/fig4_redecided.tsv"
KEY = ("phi", "seed", "zeta_n", "mu", "time")
try:
    again = {tuple(r[k] for k in KEY): r for r in csv.DictReader(open(REDECIDED), delimiter="\t")}
except FileNotFoundError:
    again = {}
rows = [again.get(tuple(r[k] for k in KEY), r) for r in rows]
cols = ["phi", "zeta_n", "mu", "seed", "T", "stress_ratio", "z_ratio", "surviving_fraction", "kinetic_per_sphere",
        "verdict", "static_verdict", "static_contacts", "dem_s", "static_s", "witness", "witness_s"]
with open("validation/n2000/fig4_time.csv", "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(cols)
    for r in rows:
        w.writerow([r["phi"], r["zeta_n"], r["mu"], r["seed"], r["time"], r["stress_ratio"], r["z_ratio"],
                    r["surviving_fraction"], r["kinetic_per_sphere"], r["dem_verdict"], r["static_verdict"],
                    r["contacts"], r["dem_s"], r["static_s"], r.get("witness", "none"), r.get("witness_s", "nan")])

series = defaultdict(list)
for r in rows:
    series[(r["zeta_n"], r["mu"], r["phi"], r["seed"])].append(r)
dampings = sorted({k[0] for k in series}, key=float)
fig, axes = plt.subplots(2, len(dampings), figsize=(4.2 * len(dampings), 6.5), squeeze=False, sharex=True)
phis = sorted({k[2] for k in series}, key=float)
cmap = plt.get_cmap("viridis")
for (z, mu, phi, seed), rs in sorted(series.items(), key=lambda kv: (float(kv[0][0]), float(kv[0][2]))):
    rs.sort(key=lambda r: float(r["time"]))
    col = dampings.index(z)
    colour = cmap(phis.index(phi) / max(1, len(phis) - 1))
    t = [float(r["time"]) for r in rs]
    for row, key in ((0, "stress_ratio"), (1, "z_ratio")):
        ax = axes[row][col]
        y = [max(abs(float(r[key])), 1e-7) for r in rs]
        ax.plot(t, y, "-", color=colour, lw=1, label=r"$\phi$ = %s" % phi if row == 0 else None)
        for tt, yy, r in zip(t, y, rs):
            jammed = r["dem_verdict"] == "jammed"
            ax.plot([tt], [yy], "o", color=colour, mfc=colour if jammed else "white", ms=6)
    verdicts = [r["dem_verdict"] for r in rs]
    print("phi %s zeta_n %s mu %s seed %s: %s%s" % (phi, z, mu, seed, " -> ".join(
        "%s at T = %s" % (v, r["time"]) for v, r in zip(verdicts, rs)), "" if len(set(verdicts)) == 1 else "  (changes)"))
for col, z in enumerate(dampings):
    a0, a1 = axes[0][col], axes[1][col]
    a0.set_title(r"$\zeta_n$ = %s, $\mu$ = %s" % (z, rows[0]["mu"]))
    a0.axhline(0.1, color="grey", ls=":", lw=1)
    a1.axhline(0.5, color="grey", ls=":", lw=1)
    for a in (a0, a1):
        a.set_xscale("log")
        a.set_yscale("log")
    a0.set_ylabel(r"stress ratio $\sigma_{final}/\sigma_0$" if col == 0 else "")
    a1.set_ylabel(r"$Z_{final}/Z_0$" if col == 0 else "")
    a1.set_xlabel(r"observation time $T$ ($\tau$)")
axes[0][0].legend(fontsize=7, loc="lower left")
fig.suptitle("N = 2000, seed 1: dem-friction's verdict (filled: jammed; dotted: its thresholds) against T", fontsize=10)
fig.tight_layout()
fig.savefig("validation/n2000/figures/fig4_time.png", dpi=110)
