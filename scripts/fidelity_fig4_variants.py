#!/usr/bin/python3
"""Fig. 4 at N = 2000 beyond the study's start (issue 26.3-26.4), from the committed rows of
bench/fig4_start_variants.sh and bench/dem_msd.sh (clock verdict, T = 200):

  fig4_start_variants.tsv  the start variants (caption / methods / gr_tol / no_step / small_step /
                           ladder / ladder_no_step) at mu = 10, zeta_n = 0, 3, 30, seeds 1-10 at
                           0.57-0.59 (the ladder ones: seeds 1-5 at 0.57-0.58)
  fig4_mu_refine.tsv       the caption start on a finer mu grid between the bracketing decades
  fig4_mu_refine_static.tsv  the same runs again with the static verdict too (session 19: 0.627)
  dem_msd.tsv              mean squared displacements of the DEM (and of ISO jamming)
  fig4_mu_min.csv          mu_min from geometry of the steady states (bench/n2000_mu_min.py), drawn
                           beside the thresholds in fig4a_refined.png when present
  fig4_mu_min_fine.csv     the same searched again on some states (--mu-rtol 0.1, more rounds): a
                           state's brackets are intersected (each end is certified on its own)

The caption variant's rows at mu = 10 and 100, T = 200, also come from fig4_time.tsv,
fig4_time_seeds23.tsv and fig4_seeds.tsv (the same runs by bench/fig4-static-verdict.sh, with
both verdicts; they have no Z0).

Writes validation/n2000/fig4_variants.csv: per (variant, phi, zeta_n, mu) the seeds, the
number jammed by the clock, the fraction with its 95 % Wilson interval, the same by the static
test where the rows have it (static_verdict: feasible / infeasible; timeouts undecided), the mean Z0 (Z of the start after
the compression and the strain step) and the mean final Z of the jammed runs, the mean surviving
fraction of the jammed runs; and, per (phi, zeta_n) of the refined grid, the threshold mu where
the fraction jammed first reaches 1/2 (interpolated in log mu between the grid points), by the
clock (threshold_mu) and, where two grid points have static verdicts, by the static test
(threshold_mu_static); and fig4_static_by_z.csv: per (clock verdict, static verdict) the runs and
the ranges of their final Z and stress ratio. Prints a
summary. Run from the repository root: /usr/bin/python3 scripts/fidelity_fig4_variants.py"""
import csv
import math
import os
from collections import defaultdict

import sjio

D = "validation/n2000"


def read(name):
    path = os.path.join(D, name)
    return list(csv.DictReader(open(path), delimiter="\t")) if os.path.exists(path) else []


runs = {}
for name in ["fig4_time.tsv", "fig4_time_seeds23.tsv", "fig4_seeds.tsv", "fig4_redecided.tsv"]:   # the caption start (T = 200)
    for r in read(name):
        if r["time"] == "200":
            runs[("caption", r["phi"], r["seed"], r["zeta_n"], "%g" % float(r["mu"]))] = {
                "verdict": r["dem_verdict"], "static_verdict": r["static_verdict"], "z_initial": None,
                "z_final": None, "surviving_fraction": r["surviving_fraction"]}
DECIDED = ("feasible", "infeasible")
for name in ["fig4_mu_refine.tsv", "fig4_mu_refine_static.tsv", "fig4_start_variants.tsv"]:
    for r in read(name):
        key = (r["variant"], r["phi"], r["seed"], r["zeta_n"], "%g" % float(r["mu"]))
        # The same run (the DEM is deterministic) tested again: a static verdict decided before
        # stands against a later timeout or a row without one.
        old = runs.get(key, {}).get("static_verdict")
        if old in DECIDED and r.get("static_verdict") not in DECIDED:
            r = dict(r, static_verdict=old)
        runs[key] = r

# Z0 of the caption start depends on the state only (not on mu or zeta_n): where a row lacks
# it, it is taken from another run of that state (dem_msd.tsv, the refined grid).
z0 = {}
for r in read("dem_msd.tsv"):
    if r["run"] == "dem":
        z0[(r["phi"], r["seed"])] = r["z_initial"]
for (v, phi, seed, z, mu), r in runs.items():
    if v == "caption" and r.get("z_initial"):
        z0[(phi, seed)] = r["z_initial"]
for (v, phi, seed, z, mu), r in runs.items():
    if v == "caption" and not r.get("z_initial"):
        r["z_initial"] = z0.get((phi, seed))

points = defaultdict(list)
for (v, phi, seed, z, mu), r in runs.items():
    points[(v, phi, z, "%g" % float(mu))].append(r)


def mean(xs):
    xs = [float(x) for x in xs if x not in (None, "")]
    return sum(xs) / len(xs) if xs else float("nan")


rows = []
for (v, phi, z, mu), rs in sorted(points.items(), key=lambda kv: (kv[0][0], float(kv[0][1]), float(kv[0][2]), float(kv[0][3]))):
    n, k = len(rs), sum(r["verdict"] == "jammed" for r in rs)
    lo, hi = sjio.wilson(k, n, 1.96)
    jam = [r for r in rs if r["verdict"] == "jammed"]
    dec = [r for r in rs if r.get("static_verdict") in ("feasible", "infeasible")]
    ks = sum(r["static_verdict"] == "feasible" for r in dec)
    slo, shi = sjio.wilson(ks, len(dec), 1.96)
    rows.append({"variant": v, "phi": phi, "zeta_n": z, "mu": mu, "seeds": n, "jammed": k,
                 "fraction": "%.3f" % (k / n), "lo": "%.3f" % lo, "hi": "%.3f" % hi,
                 "static_decided": len(dec), "static_jammed": ks,
                 "static_fraction": "%.3f" % (ks / len(dec)) if dec else "",
                 "static_lo": "%.3f" % slo if dec else "", "static_hi": "%.3f" % shi if dec else "",
                 "z_initial": "%.3f" % mean(r["z_initial"] for r in rs),
                 "z_final_jammed": "%.3f" % mean(r["z_final"] for r in jam),
                 "surviving_jammed": "%.3f" % mean(r["surviving_fraction"] for r in jam),
                 "threshold_mu": "", "threshold_mu_static": ""})

# The threshold on the refined grid: the first mu where the fraction reaches 1/2, interpolated
# in log mu from the grid point below (each (phi, zeta_n) of fig4_mu_refine.tsv).
refined = {(r["phi"], r["zeta_n"]) for r in read("fig4_mu_refine.tsv")}


def threshold(phi, z, rule):
    """The first mu where the fraction jammed by `rule` (clock: the run's verdict; static: among
    the runs the static test decided) reaches 1/2, log-interpolated from the grid point below."""
    col = "threshold_mu" if rule == "clock" else "threshold_mu_static"
    frac = ((lambda r: r["jammed"] / r["seeds"]) if rule == "clock"
            else (lambda r: r["static_jammed"] / r["static_decided"] if r["static_decided"] else None))
    pts = sorted((float(r["mu"]), frac(r), r) for r in rows
                 if r["variant"] == "caption" and r["phi"] == phi and r["zeta_n"] == z and frac(r) is not None)
    counts = ", ".join("%g: %d/%d" % (m, (r["jammed"], r["static_jammed"])[rule == "static"],
                                      (r["seeds"], r["static_decided"])[rule == "static"]) for m, _, r in pts)
    if rule == "static" and len(pts) < 2:
        return
    if pts and pts[0][1] >= 0.5:   # already at the grid's smallest mu: only an upper bound
        pts[0][2][col] = "<= %g" % pts[0][0]
        print("threshold mu (%s), phi %s, zeta_n %s: <= %g (at least half jam at the grid's smallest mu)   (%s)"
              % (rule, phi, z, pts[0][0], counts))
        return
    thr = None
    for (m0, f0, _), (m1, f1, r1) in zip(pts, pts[1:]):
        if f0 < 0.5 <= f1:
            thr = math.exp(math.log(m0) + (math.log(m1) - math.log(m0)) * (0.5 - f0) / (f1 - f0))
            r1[col] = "%.3g in (%g, %g]" % (thr, m0, m1)
            thresholds[(phi, z, rule)] = (thr, m0, m1)
            break
    print("threshold mu (%s), phi %s, zeta_n %s: %s   (%s)" % (rule, phi, z, "%.3g" % thr if thr else "none on the grid",
                                                             counts))


thresholds = {}   # (phi, zeta_n, rule) -> (threshold, grid point below, grid point at or above)
refined_static = {(r["phi"], r["zeta_n"]) for r in read("fig4_mu_refine_static.tsv")}
for phi, z in sorted(refined, key=lambda t: (float(t[0]), float(t[1]))):
    threshold(phi, z, "clock")
    if (phi, z) in refined_static:   # the static test on the refined grid itself, not only at 10 and 100
        threshold(phi, z, "static")

with open(os.path.join(D, "fig4_variants.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
# What separates the clock's jammed runs that a frictional network holds from those it does not:
# per (clock verdict, static verdict) over every run with a final Z (the start-variant and
# refined-grid rows), the count and the ranges of the final Z (all spheres) and of the stress
# ratio over the last tenth. fig4_static_by_z.csv.
by_z = defaultdict(list)
for r in runs.values():
    if r.get("z_final") and r.get("static_verdict") in ("feasible", "infeasible", "timeout"):
        by_z[(r["verdict"], r["static_verdict"])].append((float(r["z_final"]), float(r["stress_ratio"])))
# The smallest final Z of a balanced run: how many runs of each group end at or above it (the
# undecided ones above it are the candidates for a network).
z_balanced = min((z for z, _ in by_z.get(("jammed", "feasible"), [])), default=float("nan"))
with open(os.path.join(D, "fig4_static_by_z.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["clock_verdict", "static_verdict", "runs", "z_final_min", "z_final_median", "z_final_max",
                "stress_ratio_min", "stress_ratio_max", "runs_at_or_above_least_balanced_z"])
    for (cv, sv), xs in sorted(by_z.items()):
        zs, ss = sorted(x[0] for x in xs), sorted(x[1] for x in xs)
        above = sum(z >= z_balanced for z in zs)
        w.writerow([cv, sv, len(xs), "%.3f" % zs[0], "%.3f" % zs[len(zs) // 2], "%.3f" % zs[-1],
                    "%.4f" % ss[0], "%.4f" % ss[-1], above])
        print("clock %-8s static %-10s %3d runs  Z final %.3f-%.3f (median %.3f)  stress ratio %.4f-%.4f"
              "  %d at Z >= %.3f" % (cv, sv, len(xs), zs[0], zs[-1], zs[len(zs) // 2], ss[0], ss[-1], above,
                                     z_balanced))

for r in rows:
    if r["variant"] != "caption" or r["mu"] == "10":
        print("%-10s phi %-5s zeta_n %-2s mu %-4s clock %2d/%-2d static %s  Z0 %s  Z final (jammed) %s  surviving %s"
              % (r["variant"], r["phi"], r["zeta_n"], r["mu"], r["jammed"], r["seeds"],
                 "%d/%d" % (r["static_jammed"], r["static_decided"]) if r["static_decided"] else "-",
                 r["z_initial"], r["z_final_jammed"], r["surviving_jammed"]))

# The figure: fraction jammed per start variant at each (phi, zeta_n) the variants ran (mu = 10),
# by the static test where it decided (the clock where no row has it), 95 % Wilson bars.
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ORDER = ["caption", "small_step", "no_step", "methods", "gr_tol", "ladder", "ladder_no_step"]
pairs = sorted({(r["phi"], r["zeta_n"]) for r in rows if r["variant"] != "caption" and r["mu"] == "10"},
               key=lambda t: (float(t[1]), float(t[0])))
if pairs:
    fig, ax = plt.subplots(figsize=(7.5, 3.4))
    width = 0.8 / len(ORDER)
    for k, v in enumerate(ORDER):
        xs, ys, lo, hi = [], [], [], []
        for i, (phi, z) in enumerate(pairs):
            r = [r for r in rows if (r["variant"], r["phi"], r["zeta_n"], r["mu"]) == (v, phi, z, "10")]
            if not r:
                continue
            r = r[0]
            f, a, b = ((r["static_fraction"], r["static_lo"], r["static_hi"]) if r["static_decided"]
                       else (r["fraction"], r["lo"], r["hi"]))
            xs.append(i + (k - (len(ORDER) - 1) / 2) * width), ys.append(float(f))
            lo.append(float(f) - float(a)), hi.append(float(b) - float(f))
            k_n = (r["static_jammed"], r["static_decided"]) if r["static_decided"] else (r["jammed"], r["seeds"])
            ax.text(xs[-1], 0.01, "%d/%d" % k_n, ha="center", va="bottom", fontsize=5, rotation=90)
        ax.bar(xs, ys, width * 0.9, yerr=[lo, hi], capsize=2, label=v)
    ax.axhline(0.5, color="k", lw=0.6, ls=":")
    ax.set_xticks(range(len(pairs)))
    ax.set_xticklabels([r"$\phi$ = %s, $\zeta_n$ = %s" % p for p in pairs], fontsize=7)
    ax.set_ylabel("fraction jammed (static test)")
    ax.set_ylim(0, 1.05)
    ax.set_title(r"Fig. 4 start variants at N = 2000, $\mu$ = 10, T = 200 (95 % Wilson intervals)", fontsize=8)
    ax.legend(frameon=False, fontsize=6, ncol=4, loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(D, "figures", "fig4_start_variants.png"), dpi=150)

# Fig. 4 (a) on the refined grid: the threshold mu against phi per damping, by the clock (filled)
# and by the static test (open), the bar the grid interval (m0, m1] that holds it; beside it the
# isotropic frictional jamming line phi_J(mu) (ISO, dem-compress, fig4_iso.csv). Densities where
# no seed jams up to mu = 100 are marked at the top.
fig, ax = plt.subplots(figsize=(6.4, 3.6))
COLORS = {"0": "C0", "3": "C1", "30": "C2"}
for z, color in COLORS.items():
    for rule, face, dx in (("clock", color, -0.0012), ("static", "white", 0.0012)):
        pts = sorted((float(phi), t) for (phi, zz, rr), t in thresholds.items() if zz == z and rr == rule)
        if not pts:
            continue
        xs = [p + dx for p, _ in pts]
        ys = [t[0] for _, t in pts]
        # The bar is the grid interval (m0, m1]; a threshold at m1 itself (exactly 1/2 there) has
        # none above, to rounding.
        below = [max(t[0] - t[1], 0) for _, t in pts]
        above = [max(t[2] - t[0], 0) for _, t in pts]
        ax.errorbar(xs, ys, yerr=[below, above], fmt="o",
                    mfc=face, mec=color, ecolor=color, ms=5, capsize=2, lw=0.8,
                    label=r"$\zeta_n$ = %s, %s" % (z, rule))
        ax.plot(xs, ys, color=color, lw=0.6, ls="-" if rule == "clock" else "--")
    # No threshold up to mu = 100: every seed unjammed at the largest mu (caption rows at mu = 100).
    none = [float(r["phi"]) for r in rows if r["variant"] == "caption" and r["zeta_n"] == z and r["mu"] == "100"
            and r["jammed"] == 0]
    shift = {"0": -0.0015, "3": 0.0, "30": 0.0015}[z]
    ax.plot([p + shift for p in none], [150] * len(none), "v", color=color, ms=4)
def read_rows(name):
    path = os.path.join(D, name)
    return ([r for r in csv.DictReader(l for l in open(path) if not l.startswith("#"))]
            if os.path.exists(path) else [])


# fig4_mu_min.csv (every state, --mu-rtol 1) and fig4_mu_min_fine.csv (some states searched again,
# --mu-rtol 0.1 and more rounds). One row per state: the witness searches' where any exist (the
# true cone's), else the LP's. Each end of a witness bracket is certified on its own (mu_lo by a
# virtual motion excluding every network below it, mu_hi by a network checked in double), so
# several searches of one state give the intersection: the largest mu_lo, the smallest mu_hi.
best = {}
for r in read_rows("fig4_mu_min.csv") + read_rows("fig4_mu_min_fine.csv"):
    k = (r["phi"], r["seed"])
    if k not in best or (best[k]["search"] != "witness" and r["search"] == "witness"):
        best[k] = dict(r, searches=1)
        continue
    if r["search"] != "witness" or best[k]["search"] != "witness":
        continue
    b = best[k]
    b["searches"] += 1
    if r["mu_lo"] and (not b["mu_lo"] or float(r["mu_lo"]) > float(b["mu_lo"])):
        b["mu_lo"] = r["mu_lo"]
    if r["verdict"] == "feasible" and (b["verdict"] != "feasible" or float(r["mu_hi"]) < float(b["mu_hi"])):
        b["mu_hi"], b["verdict"] = r["mu_hi"], "feasible"
mu_min = [best[k] for k in sorted(best, key=lambda k: (float(k[0]), int(k[1])))]
mu_min_first = next((r for r in mu_min if r["verdict"] == "feasible" and r["mu_lo"] and r["mu_hi"]), None)
for r in mu_min:
    print("mu_min from geometry, phi %s seed %s (%s%s): %s" % (
        r["phi"], r["seed"], r["search"], ", %d searches intersected" % r["searches"] if r["searches"] > 1 else "",
        "[%.3g, %.3g]" % (float(r["mu_lo"]), float(r["mu_hi"])) if r["verdict"] == "feasible" else
        "none up to 100" if r["verdict"] == "infeasible" else
        "above %.3g, none found up to 100" % float(r["mu_lo"]) if r["verdict"] == "undecided" and r["mu_lo"] else
        r["verdict"]))
iso_path = os.path.join(D, "fig4_iso.csv")
iso = ([r for r in csv.DictReader(l for l in open(iso_path) if not l.startswith("#"))]
       if os.path.exists(iso_path) else [])
if iso:
    ax.plot([float(r["phi_j"]) for r in iso], [float(r["mu"]) for r in iso], "k:", marker="x", ms=4, lw=0.8,
            label=r"ISO $\phi_J(\mu)$")
# mu_min from geometry (force-balance, bench/n2000_mu_min.py): the least mu at which the steady
# state's contacts (r < sigma + 1e-5, what the DEM starts from) carry a balanced network, as the
# bracket [mu_lo, mu_hi] holding it; one grey bar per state (the seeds side by side), an open
# triangle at the top where none balances up to mu = 100, a dotted line from mu_lo up where the
# search certified none below mu_lo and found no network up to 100 (undecided).
for r in mu_min:
    x = float(r["phi"]) + 0.0007 * (int(r["seed"]) - 5.5)  # seeds 1-10 within +-0.0032 of phi
    if r["verdict"] == "infeasible":
        ax.plot([x], [150], "^", mfc="white", mec="0.4", ms=4)
    elif r["verdict"] == "undecided" and r["mu_lo"]:  # none below mu_lo, no network found up to 100
        ax.plot([x, x], [float(r["mu_lo"]), 100], color="0.5", lw=1, ls=":")
    elif r["verdict"] == "feasible" and r["mu_lo"] and r["mu_hi"]:
        ax.plot([x, x], [max(float(r["mu_lo"]), 0.011), float(r["mu_hi"])], color="0.5", lw=3, alpha=0.7,
                solid_capstyle="butt", label="geometry: steady state balances ($\\mu_{min}$ bracket)"
                if r is mu_min_first else None)
ax.set_yscale("log")
ax.set_ylim(0.01, 300)
ax.set_xlabel(r"$\phi$")
ax.set_ylabel(r"threshold $\mu$ (fraction jammed crosses 1/2)")
ax.set_title("Fig. 4 (a) at N = 2000, refined grid, T = 200 (\u25bc: none up to 100); grey: $\\mu_{min}$ of the\n"
             "steady state's contacts from geometry (force-balance; \u25b3: none up to 100)", fontsize=6.5)
ax.legend(frameon=False, fontsize=5.5, loc="center left", bbox_to_anchor=(1.01, 0.5))
fig.tight_layout()
fig.savefig(os.path.join(D, "figures", "fig4a_refined.png"), dpi=150)
