#!/usr/bin/python3
"""Fig. 4's verdict against observation time at N = 2000 (issue 26.1), from the rows of
bench/fig4_time_grid.py (validation/n2000/fig4_time_grid.tsv: one DEM run per (phi, zeta_n, mu,
seed) to T = 1000, looked at with --snapshot-at T = 10, 20, 50, 100, 200, 500; both verdicts at
every T). Writes
  validation/n2000/fig4_time.csv: the issue's columns first (phi, zeta_n, mu, seed, T,
      stress_ratio, z_ratio, surviving_fraction, kinetic_per_sphere, verdict), then the static
      verdict (force-balance on the state's own contacts at the run's mu), how it was decided
      (witness found / certified infeasible / LP / timeout) and the seconds;
  validation/n2000/fig4_time_limits.csv: per (zeta_n, mu, T) and rule, the lowest density
      jammed by at least half of its seeds with every decided density above it too ('?': a
      density at or just below it was not decided, '?' alone: none decided is jammed, some density is
      undecided; 'none': the densest is not jammed);
  validation/n2000/figures/fig4_time.png: per (zeta_n, mu) a map of phi against T coloured by
      the fraction jammed by the clock rule, the static test's jammed / decided seeds in each cell;
  validation/n2000/figures/fig4_time_curves.png: the same as curves, the fraction jammed against
      T per (phi, zeta_n), one row of panels per mu, the clock rule solid, the static test dashed
      (over its decided seeds; a T where none is decided is left out);
and prints the counts that docs/fidelity.md quotes: series whose verdict changes with T, the
agreement of each T's verdicts with the clock's at T = 1000, the limits.
Run from the repository root: /usr/bin/python3 scripts/fidelity_fig4_time.py [GRID.tsv]"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

src = sys.argv[1] if len(sys.argv) > 1 else "validation/n2000/fig4_time_grid.tsv"
# The last row per (phi, zeta_n, mu, seed, T): REDECIDE=1 reruns append the re-decided ones.
rows = list({(r["phi"], r["zeta_n"], r["mu"], r["seed"], r["T"]): r
             for r in csv.DictReader(open(src), delimiter="\t")}.values())
f = float
COLS = ["phi", "zeta_n", "mu", "seed", "T", "stress_ratio", "z_ratio", "surviving_fraction", "kinetic_per_sphere",
        "verdict", "static_verdict", "static_contacts", "witness", "static_s", "dem_s"]
rows.sort(key=lambda r: (f(r["zeta_n"]), f(r["mu"]), f(r["phi"]), int(r["seed"]), f(r["T"])))
with open("validation/n2000/fig4_time.csv", "w", newline="") as out:
    w = csv.writer(out)
    w.writerow(COLS)
    for r in rows:
        w.writerow([r[c] for c in COLS])

JAM = {"jammed": True, "unjammed": False, "feasible": True, "infeasible": False}
series = defaultdict(dict)  # (zeta_n, mu, phi, seed) -> T -> row
for r in rows:
    series[(r["zeta_n"], r["mu"], r["phi"], r["seed"])][r["T"]] = r
times = sorted({r["T"] for r in rows}, key=f)
t_end = times[-1]
dampings = sorted({k[0] for k in series}, key=f)
mus = sorted({k[1] for k in series}, key=f)
phis = sorted({k[2] for k in series}, key=f)


def fraction(z, mu, phi, T, col):
    """(jammed, decided, seeds) at (zeta_n, mu, phi, T) by the verdict in column col."""
    vs = [s[T][col] for (zz, mm, pp, _), s in series.items() if (zz, mm, pp) == (z, mu, phi) and T in s]
    dec = [JAM[v] for v in vs if v in JAM]
    return sum(dec), len(dec), len(vs)


def lowest_jammed(fr):
    """The lowest density jammed in at least half of its decided seeds, every decided density above
    it too (densities not run are passed over); None if the densest decided one is not. A density
    run but not decided (static test: timeout) is passed over too, and marks the limit with '?'."""
    lowest, unsure = None, False
    for i in range(len(phis) - 1, -1, -1):
        j, d, n = fr[i]
        if not n:
            continue
        if not d:
            unsure = True
            continue
        if 2 * j < d:
            break
        lowest = phis[i]
    if unsure:
        return lowest + "?" if lowest else "?"
    return lowest


# 1. Does a series' verdict change with T?
print("fig4_time: %d runs (points), %d rows, T = %s" % (len(series), len(rows), ", ".join(times)))
for col, name in (("verdict", "clock"), ("static_verdict", "static")):
    changes, late, n_ser = 0, 0, 0
    for s in series.values():
        vs = [JAM.get(s[T][col]) for T in times if T in s]
        dec = [v for v in vs if v is not None]
        if not dec:
            continue
        n_ser += 1
        changes += len(set(dec)) > 1
        late_vs = [JAM.get(s[T][col]) for T in times if T in s and f(T) >= 200]
        late_vs = [v for v in late_vs if v is not None]
        late += len(set(late_vs)) > 1
    undecided = sum(1 for r in rows if r[col] not in JAM)
    print("  %s: the verdict changes with T in %d of %d series (%d of them after T = 200); %d of %d rows undecided"
          % (name, changes, n_ser, late, undecided, len(rows)))
    # Changes that are not a single jammed -> unjammed step (reentrant verdicts), over the decided
    # verdicts in order of T (an undecided T between two decided ones does not hide a change).
    def decided_sequence(s):
        return [JAM[s[T][col]] for T in times if T in s and s[T][col] in JAM]

    def reentrant(seq):
        steps = [(a, b) for a, b in zip(seq, seq[1:]) if a != b]
        return len(steps) > 1 or any(not a and b for a, b in steps)

    multi = [k for k, s in series.items() if reentrant(decided_sequence(s))]
    print("    unjammed -> jammed at a later T (or more than one change): %d series%s" % (
        len(multi), (": " + "; ".join("phi %s zeta_n %s mu %s seed %s" % (k[2], k[0], k[1], k[3]) for k in multi[:8]))
        if multi else ""))

# 2. Each T's verdicts against the clock rule at the longest T.
print("  agreement with the clock rule at T = %s (rows decided at both):" % t_end)
for T in times:
    out_line = []
    for col, name in (("verdict", "clock"), ("static_verdict", "static")):
        agree = tot = 0
        for s in series.values():
            if T in s and t_end in s and s[T][col] in JAM and s[t_end]["verdict"] in JAM:
                tot += 1
                agree += JAM[s[T][col]] == JAM[s[t_end]["verdict"]]
        out_line.append("%s %d/%d" % (name, agree, tot))
    print("    T = %5s: %s" % (T, ", ".join(out_line)))

# 3. The lower density limit per (zeta_n, mu, T) and rule.
with open("validation/n2000/fig4_time_limits.csv", "w", newline="") as out:
    w = csv.writer(out)
    w.writerow(["zeta_n", "mu", "T", "rule", "lowest_jammed_phi", "fractions"])
    for z in dampings:
        for mu in mus:
            for T in times:
                for col, name in (("verdict", "clock"), ("static_verdict", "static")):
                    fr = [fraction(z, mu, p, T, col) for p in phis]
                    lowest = lowest_jammed(fr) or "none"
                    w.writerow([z, mu, T, name, lowest,
                                " ".join("%s:%d/%d%s" % (p, j, d, "+%du" % (n - d) if n > d else "")
                                         for p, (j, d, n) in zip(phis, fr))])
for z in dampings:
    for mu in mus:
        lims = []
        for col in ("verdict", "static_verdict"):
            seq = []
            for T in times:
                seq.append(lowest_jammed([fraction(z, mu, p, T, col) for p in phis]) or "-")
            lims.append(" / ".join(seq))
        print("  limit zeta_n %s mu %s (T = %s): clock %s; static %s" % (z, mu, ", ".join(times), lims[0], lims[1]))

# The same as a markdown table (docs/fidelity.md): per (zeta_n, mu), the limit at each T by the
# clock / by the static test.
print("\n| zeta_n, mu | " + " | ".join("T = %s" % T for T in times) + " |")
print("|---|" + "---|" * len(times))
for z in dampings:
    for mu in mus:
        cells = []
        for T in times:
            c, st = (lowest_jammed([fraction(z, mu, p, T, col) for p in phis]) or "none"
                     for col in ("verdict", "static_verdict"))
            cells.append(c if c == st else "%s / %s" % (c, st))
        print("| %s, %s | %s |" % (z, mu, " | ".join(cells)))

def label_panel(ax, a, b, z, ylabel):
    """Panel (row a: a mu, column b: a damping) of a grid of panels: the damping over the top
    row, the row's label on the left column, the time axis under the bottom row."""
    if a == 0:
        ax.set_title(r"$\zeta_n$ = %s" % z, fontsize=9)
    if b == 0:
        ax.set_ylabel(ylabel, fontsize=8)
    if a == len(mus) - 1:
        ax.set_xlabel(r"observation time $T$ ($\tau$)", fontsize=8)


# 4. The figure: per (zeta_n, mu) a map of phi against T, coloured by the fraction jammed by
# the clock rule, with the static test's count written in each cell (j/d: jammed / decided
# seeds; "?": none decided).
fig, axes = plt.subplots(len(mus), len(dampings), figsize=(3.6 * len(dampings), 2.4 * len(mus)), squeeze=False,
                         sharex=True, sharey=True)
for a, mu in enumerate(mus):
    for b, z in enumerate(dampings):
        ax = axes[a][b]
        grid = [[float("nan")] * len(times) for _ in phis]
        for k, phi in enumerate(phis):
            for c, T in enumerate(times):
                j, d, n = fraction(z, mu, phi, T, "verdict")
                if not d:  # not run, or refused by dem-friction
                    continue
                grid[k][c] = j / d
                js, ds, _ = fraction(z, mu, phi, T, "static_verdict")
                ax.text(c, k, "%d/%d" % (js, ds) if ds else "?", ha="center", va="center", fontsize=6,
                        color="black" if j / d > 0.5 else "white")
        im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis", vmin=0, vmax=1)
        ax.set_xticks(range(len(times)))
        ax.set_xticklabels(times, fontsize=7)
        ax.set_yticks(range(len(phis)))
        ax.set_yticklabels(phis, fontsize=7)
        label_panel(ax, a, b, z, r"$\mu$ = %s: $\phi$" % mu)
n_seeds = len({k[3] for k in series})
fig.colorbar(im, ax=axes, shrink=0.5, label="fraction jammed (clock rule)")
fig.suptitle("N = 2000, Fig. 4's verdict against observation time (one run per point to T = %s, up to %d seed%s):\n"
             "colour: dem-friction's clock rule; text: the static test, jammed / decided seeds" % (
                 t_end, n_seeds, "s" if n_seeds > 1 else ""), fontsize=9)
fig.savefig("validation/n2000/figures/fig4_time.png", dpi=100)

# 5. The same as curves: the fraction jammed against T, a line per phi, per (zeta_n, mu).
fig, axes = plt.subplots(len(mus), len(dampings), figsize=(3.6 * len(dampings), 2.4 * len(mus)), squeeze=False,
                         sharex=True, sharey=True)
colours = plt.cm.plasma([k / max(1, len(phis) - 1) * 0.85 for k in range(len(phis))])
for a, mu in enumerate(mus):
    for b, z in enumerate(dampings):
        ax = axes[a][b]
        for k, phi in enumerate(phis):
            for col, style in (("verdict", "-"), ("static_verdict", "--")):
                pts = [(f(T), j / d) for T in times for j, d, n in [fraction(z, mu, phi, T, col)] if d]
                if pts:
                    ax.plot(*zip(*pts), style, marker="o" if col == "verdict" else "x", ms=3, lw=1, color=colours[k],
                            label=phi if (col == "verdict" and a == 0 and b == 0) else None)
        ax.set_xscale("log")
        ax.set_ylim(-0.05, 1.05)
        label_panel(ax, a, b, z, r"$\mu$ = %s: fraction jammed" % mu)
axes[0][0].legend(title=r"$\phi$", fontsize=6, title_fontsize=7, frameon=False, loc="center left")
fig.suptitle("N = 2000, Fig. 4's fraction jammed against observation time (up to %d seed%s per point):\n"
             "solid: dem-friction's clock rule; dashed: the static test (force-balance), over its decided seeds" % (
                 n_seeds, "s" if n_seeds > 1 else ""), fontsize=9)
fig.savefig("validation/n2000/figures/fig4_time_curves.png", dpi=100)
