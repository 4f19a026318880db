#!/usr/bin/python3
"""Errors of the thresholds in docs/fidelity.md, with the run (seed) as the independent unit
where the committed data allow it, and bounds where they do not.

What is committed (validation/n2000/): per-point percolation probabilities with a binomial
error over all configurations of all seeds (percolation.csv, fig3d*.csv: 55 configurations =
5 seeds x 11 snapshots at d_gamma = 5e-5, 30 = 5 x 6 at 1e-5), and Table I per density with
the error scripts/fabric_stats.py quotes: the larger of the pooled standard error and the
standard error of the 5 seed means (table1*.csv). The per-seed numbers themselves are not
committed: percolate's per-configuration output (`percolate --format json`, one record per
file and frame) and fabric's per_file records (fabric.json) of the reference run directory
are not in the repository. So:

  crossing rows   the Z = 4 crossing at both steps, recomputed from table1*.csv exactly as
                  scripts/collect_reference.py does (piecewise linear, the error from 2000
                  normal redraws of every Z within its quoted error, random.Random(1)); its
                  inputs' errors are already seed-aware. Also the crossing of the paper's own
                  Table I (no error), and Z(0.55) - 4 in units of our error.
  crossing_fit    the same crossing read off a weighted least-squares polynomial through more
                  than two densities (scripts/crossing.py fit_crossing: the root in the fitted
                  range, its error from 2000 redraws of every Z and a refit, chi^2 per degree of
                  freedom): a line through 0.54-0.58 (4 densities), a quadratic through
                  0.50-0.59 (6), a cubic through 0.45-0.627 (all 9); their spread is the model
                  error the two-point interpolation hides.
  perc rows       for every percolation point with 0 < P < 1: the binomial error (committed)
                  and the smallest and largest standard error of the mean over the 5 seed
                  means that the committed count allows (k = P x configurations percolating
                  configurations split in every possible way over 5 seeds of configurations/5
                  each). The true seed-block error lies between the two.
  perc_difference P(N = 500) - P(N = 2000) at each density where the two are not both 0 or both
                  1: its sign says on which side of the threshold the density lies (the
                  smaller system percolates more often below it); in units of each error.
  perc_crossing   the crossing of the N = 500 and N = 2000 curves of Z >= 6 at d_gamma = 1e-5
                  (the 0.5825 of thresholds.csv) redone with the binomial errors (a check:
                  it must give 0.5825 +- 0.0014), and with the smallest and the largest
                  seed-block errors at each point; `crossed` is the fraction of the 2000
                  redraws that cross at all between the two densities (the others are
                  dropped, as collect_reference.py drops them).

  perc_block      where validation/n2000/percolation_seeds.csv exists (bench/percolation_seeds.py,
                  the per-seed counts made again from the states): P with the standard error of
                  the seed fractions, and perc_crossing_block, the N = 500 / 2000 crossing with
                  its error and 95 % range from resampling the seeds.

Usage: /usr/bin/python3 scripts/fidelity_error_bounds.py [VALIDATION_DIR]  (default
validation/n2000); writes VALIDATION_DIR/error_bounds.csv. Runs in well under a second."""
import csv
import itertools
import math
import os
import random
import sys

from crossing import crossing as shared_crossing, fit_crossing  # noqa: E402

VAL = sys.argv[1] if len(sys.argv) > 1 else "validation/n2000"
SEEDS = 5
PAPER_T1 = "config/reference/table1-paper.csv"


def rows(path):
    return list(csv.DictReader(l for l in open(path) if not l.startswith("#")))


def crossing(xs, ys, errs, level, draws=2000):
    """scripts/crossing.py's crossing(), with the fraction of redraws that cross."""
    return shared_crossing(xs, ys, errs, level, draws, with_fraction=True)


def seed_block_range(k, configs):
    """Smallest and largest standard error of the mean of SEEDS per-seed fractions k_i / m,
    over every split of k successes into SEEDS seeds of m = configs / SEEDS configurations."""
    m = configs // SEEDS
    assert m * SEEDS == configs, (k, configs)
    lo, hi = float("inf"), 0.0
    for split in itertools.combinations_with_replacement(range(m + 1), SEEDS):
        if sum(split) != k:
            continue
        p = [s / m for s in split]
        mean = sum(p) / SEEDS
        se = math.sqrt(sum((x - mean) ** 2 for x in p) / (SEEDS - 1) / SEEDS)
        lo, hi = min(lo, se), max(hi, se)
    return lo, hi


out = []

# --- the Z = 4 crossing ---------------------------------------------------------------------
for name, dg in [("table1.csv", "5e-5"), ("table1_dg1e-5.csv", "1e-5")]:
    t = rows(os.path.join(VAL, name))
    xs, ys, es = [float(r["phi"]) for r in t], [float(r["Z"]) for r in t], [float(r["Z_err"]) for r in t]
    x, e, frac = crossing(xs, ys, es, 4.0)
    out.append({"kind": "crossing", "quantity": "phi where Z = 4", "dgamma": dg, "n": 2000, "phi": "",
                "value": "%.4f" % x, "error": "%.4f" % e, "error_model": "Z_err as committed (max of pooled and seed)",
                "note": "from %s; %.2f of the redraws cross; (x - 0.55)/error = %+.1f" % (name, frac, (x - 0.55) / e)})
    for lo, hi, degree in [(0.54, 0.58, 1), (0.50, 0.59, 2), (0.45, 0.627, 3)]:
        sel = [i for i, v in enumerate(xs) if lo - 1e-9 <= v <= hi + 1e-9]
        fx, fe, chi2 = fit_crossing([xs[i] for i in sel], [ys[i] for i in sel], [es[i] for i in sel], 4.0, degree)
        out.append({"kind": "crossing_fit", "quantity": "phi where Z = 4, polynomial fit", "dgamma": dg, "n": 2000,
                    "phi": "%g-%g" % (lo, hi), "value": "%.4f" % fx, "error": "%.4f" % fe,
                    "error_model": "Z_err as committed; redraw and refit",
                    "note": "degree %d through %d densities, chi2/dof %.2f; (x - 0.55)/error = %+.1f"
                            % (degree, len(sel), chi2, (fx - 0.55) / fe)})
    z55 = [r for r in t if r["phi"] == "0.55"][0]
    z, ze = float(z55["Z"]), float(z55["Z_err"])
    out.append({"kind": "crossing", "quantity": "Z(0.55) - 4", "dgamma": dg, "n": 2000, "phi": "0.55",
                "value": "%.4f" % (z - 4), "error": "%.4f" % ze, "error_model": "Z_err as committed",
                "note": "(Z - 4)/error = %+.1f (the caption's 'Z > 4 for phi >= 0.55')" % ((z - 4) / ze)})
p = rows(PAPER_T1)
xs, ys = [float(r["phi"]) for r in p], [float(r["Z"]) for r in p]
x, _, _ = crossing(xs, ys, [0.0] * len(xs), 4.0, draws=0)
out.append({"kind": "crossing", "quantity": "phi where Z = 4, the paper's Table I", "dgamma": "5e-5", "n": 2000,
            "phi": "", "value": "%.4f" % x, "error": "", "error_model": "none (the paper gives none)",
            "note": "linear between the paper's 0.54 (3.88) and 0.56 (4.24); from %s" % PAPER_T1})

# --- percolation: binomial against seed-block ----------------------------------------------
perc = rows(os.path.join(VAL, "percolation.csv"))
configs = {"5e-5": 55, "1e-5": 30}
bounds = {}
for r in perc:
    P = float(r["probability"])
    if not 0.0 < P < 1.0:
        continue
    c = configs[r["dgamma"]]
    k = round(P * c)
    assert abs(k / c - P) < 1e-3, r
    lo, hi = seed_block_range(k, c)
    bounds[(r["rule"], r["dgamma"], r["n"], r["phi"])] = (lo, hi)
    out.append({"kind": "perc", "quantity": "P(%s)" % r["rule"], "dgamma": r["dgamma"], "n": r["n"], "phi": r["phi"],
                "value": "%.4f" % P, "error": "%.4f" % float(r["probability_err"]), "error_model": "binomial (committed)",
                "note": "%d of %d configurations; seed-block standard error between %.4f and %.4f" % (k, c, lo, hi)})
    out.append({"kind": "perc", "quantity": "P(%s)" % r["rule"], "dgamma": r["dgamma"], "n": r["n"], "phi": r["phi"],
                "value": "%.4f" % P, "error": "%.4f-%.4f" % (lo, hi), "error_model": "seed blocks: range allowed by the count",
                "note": "5 seeds x %d configurations" % (c // SEEDS)})

# --- P(N = 500) - P(N = 2000): which side of the threshold a density is on -----------------
def curve(n, rule="z6", dg="1e-5"):
    return {r["phi"]: (float(r["probability"]), float(r["probability_err"]))
            for r in perc if r["rule"] == rule and r["dgamma"] == dg and r["n"] == n}


def seed_err(n, ph, which, rule="z6", dg="1e-5"):
    key = (rule, dg, n, ph)
    return bounds[key][which] if key in bounds else 0.0


for rule, dg in [("z6", "5e-5"), ("stable4", "5e-5"), ("z6", "1e-5")]:
    a, b = curve("500", rule, dg), curve("2000", rule, dg)
    for ph in sorted(set(a) & set(b), key=float):
        if a[ph][0] == b[ph][0] and a[ph][0] in (0.0, 1.0):
            continue
        d = a[ph][0] - b[ph][0]
        eb = math.hypot(a[ph][1], b[ph][1])
        elo = math.hypot(seed_err("500", ph, 0, rule, dg), seed_err("2000", ph, 0, rule, dg))
        ehi = math.hypot(seed_err("500", ph, 1, rule, dg), seed_err("2000", ph, 1, rule, dg))
        out.append({"kind": "perc_difference", "quantity": "P(%s, N = 500) - P(N = 2000)" % rule, "dgamma": dg,
                    "n": "500/2000", "phi": ph, "value": "%+.4f" % d, "error": "%.4f" % eb, "error_model": "binomial (committed)",
                    "note": "difference/error = %+.1f binomial, between %+.1f and %+.1f seed-block (errors %.4f-%.4f); "
                            "> 0: below the threshold, < 0: above" % (d / eb, d / ehi, d / elo if elo else float("inf"), elo, ehi)})

# --- the Z >= 6 crossing at 1e-5 (N = 500 against N = 2000) --------------------------------
a, b = curve("500"), curve("2000")
common = [ph for ph in sorted(set(a) & set(b), key=float) if not (a[ph][0] == b[ph][0] and a[ph][0] in (0.0, 1.0))]
diff = [a[ph][0] - b[ph][0] for ph in common]


for model, errs in [("binomial (committed)", [math.hypot(a[ph][1], b[ph][1]) or 1e-3 for ph in common]),
                    ("seed blocks, smallest allowed", [math.hypot(seed_err("500", ph, 0), seed_err("2000", ph, 0)) or 1e-3 for ph in common]),
                    ("seed blocks, largest allowed", [math.hypot(seed_err("500", ph, 1), seed_err("2000", ph, 1)) or 1e-3 for ph in common])]:
    x, e, frac = crossing([float(ph) for ph in common], diff, errs, 0.0)
    out.append({"kind": "perc_crossing", "quantity": "Z >= 6: N = 500 and 2000 curves cross", "dgamma": "1e-5",
                "n": "500/2000", "phi": " ".join(common), "value": "%.4f" % x, "error": "%.4f" % e, "error_model": model,
                "note": "P differences %s with errors %s; %.2f of the redraws cross; (x - 0.585)/error = %+.1f"
                        % (" ".join("%+.3f" % d for d in diff), " ".join("%.4f" % v for v in errs), frac, (x - 0.585) / e)})

# --- percolation with the seed as the unit, from the per-seed counts ------------------------
# validation/n2000/percolation_seeds.csv (bench/percolation_seeds.py: one row per run, how many
# of its snapshots percolate), where it has been made: P with the standard error of the seed
# fractions, and the N = 500 / N = 2000 crossing with its error from resampling the seeds
# (with replacement, within each N and density; 2000 resamples, random.Random(1)).
seeds_path = os.path.join(VAL, "percolation_seeds.csv")
per_seed = {}
for r in (rows(seeds_path) if os.path.exists(seeds_path) else []):
    per_seed.setdefault((r["rule"], r["dgamma"], r["n"], r["phi"]), []).append(
        (int(r["percolating"]), int(r["configurations"])))


def pooled(runs):
    return sum(k for k, _ in runs) / sum(c for _, c in runs)


def block_se(runs):
    """The standard error of the mean of the runs' fractions k / c (the seed as the unit)."""
    f = [k / c for k, c in runs]
    m = sum(f) / len(f)
    return math.sqrt(sum((v - m) ** 2 for v in f) / (len(f) - 1) / len(f)) if len(f) > 1 else float("nan")


for (rule, dg, n, ph), runs in sorted(per_seed.items(), key=lambda kv: (kv[0][0], kv[0][1], int(kv[0][2]), float(kv[0][3]))):
    se = block_se(runs)
    P, conf = pooled(runs), sum(c for _, c in runs)
    out.append({"kind": "perc_block", "quantity": "P(%s)" % rule, "dgamma": dg, "n": n, "phi": ph, "value": "%.4f" % P,
                "error": "%.4f" % se, "error_model": "seed blocks (%d seeds)" % len(runs),
                "note": "%d of %d configurations; per seed %s; binomial error %.4f"
                        % (sum(k for k, _ in runs), conf, " ".join("%d/%d" % kc for kc in runs),
                           math.sqrt(P * (1 - P) / conf))})

for (rule, dg, n, ph), runs in sorted(per_seed.items(), key=lambda kv: (kv[0][0], kv[0][1], float(kv[0][3]))):
    other = per_seed.get((rule, dg, "2000", ph))
    if n != "500" or other is None:
        continue
    a, b = pooled(runs), pooled(other)
    if a == b and a in (0.0, 1.0):
        continue
    e = math.hypot(block_se(runs), block_se(other))
    out.append({"kind": "perc_difference_block", "quantity": "P(%s, N = 500) - P(N = 2000)" % rule, "dgamma": dg,
                "n": "500/2000", "phi": ph, "value": "%+.4f" % (a - b), "error": "%.4f" % e,
                "error_model": "seed blocks (%d / %d seeds)" % (len(runs), len(other)),
                "note": "difference/error = %+.1f; > 0: below the threshold, < 0: above" % ((a - b) / e if e else float("inf"))})

rng = random.Random(1)
for rule, dg in sorted({(k[0], k[1]) for k in per_seed}):
    phs = sorted({k[3] for k in per_seed if k[:2] == (rule, dg) and (rule, dg, "500", k[3]) in per_seed
                  and (rule, dg, "2000", k[3]) in per_seed}, key=float)
    if len(phs) < 2:
        continue

    def first_sign_change(diffs):
        for i in range(len(phs) - 1):
            a, b = diffs[i], diffs[i + 1]
            if a > 0 and b < 0:
                return float(phs[i]) + (float(phs[i + 1]) - float(phs[i])) * a / (a - b)
        return None

    best = first_sign_change([pooled(per_seed[(rule, dg, "500", ph)]) - pooled(per_seed[(rule, dg, "2000", ph)]) for ph in phs])
    got = []
    for _ in range(2000):
        diffs = []
        for ph in phs:
            a, b = per_seed[(rule, dg, "500", ph)], per_seed[(rule, dg, "2000", ph)]
            diffs.append(pooled([rng.choice(a) for _ in a]) - pooled([rng.choice(b) for _ in b]))
        c = first_sign_change(diffs)
        if c is not None:
            got.append(c)
    m = sum(got) / len(got) if got else float("nan")
    e = math.sqrt(sum((g - m) ** 2 for g in got) / (len(got) - 1)) if len(got) > 1 else float("nan")
    got.sort()
    lo, hi = (got[int(0.025 * len(got))], got[int(0.975 * len(got)) - 1]) if got else (float("nan"),) * 2
    out.append({"kind": "perc_crossing_block", "quantity": "%s: N = 500 and 2000 curves cross" % rule, "dgamma": dg,
                "n": "500/2000", "phi": " ".join(phs), "value": "none" if best is None else "%.4f" % best,
                "error": "%.4f" % e, "error_model": "seed bootstrap (2000 resamples)",
                "note": "%.2f of the resamples cross between these densities; their 95 %% range %.4f-%.4f; seeds %s"
                        % (len(got) / 2000, lo, hi, " ".join("%s:%d/%d" % (ph, len(per_seed[(rule, dg, "500", ph)]),
                                                                         len(per_seed[(rule, dg, "2000", ph)])) for ph in phs))})

path = os.path.join(VAL, "error_bounds.csv")
with open(path, "w", newline="") as f:
    f.write("# scripts/fidelity_error_bounds.py: thresholds and percolation errors, binomial against seed blocks\n")
    w = csv.DictWriter(f, fieldnames=["kind", "quantity", "dgamma", "n", "phi", "value", "error", "error_model", "note"])
    w.writeheader()
    w.writerows(out)
for r in out:
    print(",".join(str(r[k]) for k in ["kind", "quantity", "dgamma", "n", "phi", "value", "error", "error_model", "note"]))
