#!/usr/bin/python3
"""Collect the small results of the reference study (config/reference.yaml) into a directory
that is committed (validation/n2000/), from whatever has finished so far:

  table1.csv            Table I at N = 2000, d_gamma = 5e-5 (columns of issue 16), one row per
                        density whose fabric analysis exists
  table1_dg1e-5.csv     the same for the states continued at d_gamma = 1e-5 (shear.continued)
  thresholds.csv        quantity, paper, ours, ours_err, verdict: the Z = 4 crossing, the
                        Z >= 6 percolation threshold from the crossing of the largest and
                        smallest N, the D + 1 = 4 one, and the threshold mu per (phi, damping)
  grid.csv, summary.md, fig*.csv, figures/*.png   copies of the workflow's outputs
  gofr_power_law.csv    the near-contact power law g(r) ~ (r/sigma - 1)^-gamma of the steady
                        states per density and d_gamma (gofr --log-bins --find-tol over every
                        snapshot of every seed): exponent, its error over seeds, the cutoff
  steady_strain.csv     SI Fig. 1: the strain where the seed-averaged Z (r < sigma + tol) and shear
                        stress (before minimisation) of the d_gamma = 5e-5 runs first reach 98 % /
                        95 % of their plateau (the mean over strain 1-2), in windows of 0.02
  percolation.csv       every per-point percolation probability (Z >= 6 and D + 1 = 4 at 5e-5,
                        Z >= 6 at the continued step)
  freevol_tail.csv      the power-law tail P(v_f) ~ v_f^-alpha of the exact free volumes per
                        density (scripts/powerlaw.py: weighted fit over a fixed window), and of
                        the LS-jammed reference packings
  cost.csv              wall seconds per rule from benchmarks/ (core-hours: one core per job)

Usage: collect_reference.py [--merge] RESULTS_DIR OUT_DIR  (run from the repository root).

--merge: RESULTS_DIR is a new run directory holding part of the study (a machine's run that
did not survive is redone in parts): rows of the per-density tables whose key (density, N,
d_gamma, rule) it does not produce are kept from OUT_DIR, the thresholds are computed from the
merged tables (threshold mu rows of densities it has no DEM runs for are kept), its job times
are added to cost.csv, and a copied output or figure never replaces an existing one (a partial
grid.csv or figure would replace a complete one). Use it once per new run directory."""
import csv
import glob
import json
import math
import os
import re
import shutil
import subprocess
import sys

from crossing import crossing  # noqa: E402
from fabric_stats import quoted_error  # noqa: E402
import powerlaw  # noqa: E402

ARGS = [a for a in sys.argv[1:] if a != "--merge"]
MERGE = "--merge" in sys.argv[1:]
if len(ARGS) != 2:
    sys.exit("usage: collect_reference.py [--merge] RESULTS_DIR OUT_DIR")
RES, OUT = ARGS
N, DGAMMA, DG_CONT = "2000", "5e-5", "1e-5"
TOL = 1e-5
GOFR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bin", "gofr")
PAPER_T1 = {r["phi"]: r for r in csv.DictReader(l for l in open("config/reference/table1-paper.csv")
                                                  if not l.startswith("#"))}
os.makedirs(os.path.join(OUT, "figures"), exist_ok=True)


def point(n, phi, dg, mu="0", damping="0"):
    return "n~%s/phi~%s/dgamma~%s/mu~%s/damping~%s" % (n, phi, dg, mu, damping)


def densities(n, dg):
    return sorted((re.search(r"phi~([0-9.]+)", p).group(1) for p in
                   glob.glob(os.path.join(RES, "analysis", point(n, "*", dg), "fabric.json"))), key=float)


def _sort_key(value):
    try:
        return (0, float(value), "")
    except ValueError:
        return (1, 0.0, str(value))


def write_csv(path, cols, rows, digits=6, key=None):
    """rows (dicts) as CSV with these columns; floats to `digits` significant digits. With
    --merge and `key` (column names), the rows already in `path` whose key the new rows do not
    have are kept, and the table is sorted by key. Returns the rows written (kept rows as text)."""
    out = [{k: ("%.*g" % (digits, v) if isinstance(v, float) else v) for k, v in r.items()} for r in rows]
    if MERGE and key and os.path.exists(path):
        new = {tuple(str(r[k]) for k in key) for r in out}
        out += [r for r in csv.DictReader(open(path)) if tuple(r[k] for k in key) not in new]
        out.sort(key=lambda r: [_sort_key(r[k]) for k in key])
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=cols)
        w.writeheader()
        w.writerows(out)
    return out


def table1(dg, path):
    names = [("Z", "Z"), ("Q6", "Q6"), ("rattler_fraction", "rattler_fraction"), ("Z_NR", "Z_non_rattler")]
    rows = []
    for phi in densities(N, dg):
        d = json.load(open(os.path.join(RES, "analysis", point(N, phi, dg), "fabric.json")))
        row = {"phi": phi, "n": N, "configs": d["samples"],
               "seeds": len({r["file"] for r in d.get("per_file", [])}), "tol": TOL}
        for ours, key in names:
            m = d["mean"][key]["mean"]
            row[ours] = float("nan") if m is None else m
            row[ours + "_err"] = quoted_error(d, key)
        rows.append(row)
    merged = write_csv(path, ["phi", "n", "configs", "seeds", "tol"] + [k for o, _ in names for k in (o, o + "_err")],
                       rows, key=["phi", "n"])
    for r in merged:   # numbers again, for the crossings
        for o, _ in names:
            r[o], r[o + "_err"] = float(r[o]), float(r[o + "_err"])
    return merged


def rounding(stated):
    """Half a unit of the last digit the paper prints: '0.55' -> 0.005 ('~0.55' is all it says)."""
    text = str(stated)
    return 0.5 * 10 ** -(len(text.split(".")[1]) if "." in text else 0)


def verdict(paper, ours, err, k=3):
    """Agreement within k of our standard errors, allowing the paper's own rounding: a value the
    paper prints as 0.55 stands for [0.545, 0.555]."""
    if ours is None:
        return "not measured"
    if paper is None:
        return "no paper value"
    if not err == err or err == 0:
        return "no error estimate"
    dev = (ours - float(paper)) / err
    if abs(dev) <= k:
        return "agrees within %d errors (%+.1f)" % (k, dev)
    if abs(ours - float(paper)) <= k * err + rounding(paper):
        return "agrees to the paper's precision (%s = +-%g; %+.1f errors from %s)" % (paper, rounding(paper), dev, paper)
    return "disagrees (%+.1f errors)" % dev


def percolation_curves(rule, dgamma=None):
    """{n: [(phi, probability, error)]} from the per-point percolation tables at d_gamma = 5e-5
    (or at `dgamma`, the continued states of percolation.continued)."""
    name = "percolation.csv" if rule == "z6" else "percolation_stable4.csv"
    curves = {}
    for path in glob.glob(os.path.join(RES, "analysis", point("*", "*", dgamma or DGAMMA), name)):
        n, phi = re.search(r"n~(\d+)/phi~([0-9.]+)", path).groups()
        for r in csv.DictReader(l for l in open(path) if not l.startswith("#")):
            curves.setdefault(int(n), []).append((float(phi), float(r["probability"]), float(r["probability_err"])))
    return {n: sorted(v) for n, v in curves.items()}


def curves_from_table(table, rule, dgamma=None):
    """percolation_curves' {n: [(phi, probability, error)]}, from the rows of percolation.csv."""
    curves = {}
    for r in table:
        if r["rule"] == rule and float(r["dgamma"]) == float(dgamma or DGAMMA):
            curves.setdefault(int(r["n"]), []).append((float(r["phi"]), float(r["probability"]),
                                                      float(r["probability_err"])))
    return {n: sorted(v) for n, v in curves.items()}


def percolation_threshold(rule, dgamma=None, table=None):
    """(phi, error, bound) where the smallest and largest N's curves cross. Only densities where
    at least one of the two is strictly between 0 and 1 count: where both are 0 (or both 1) the
    curves touch without crossing. With no crossing among those, bound says on which side of
    them the threshold lies ("< 0.50": already P_small < P_large at the lowest), else None."""
    c = curves_from_table(table, rule, dgamma) if table is not None else percolation_curves(rule, dgamma)
    if len(c) < 2:
        return None, None, None
    a, b = c[min(c)], c[max(c)]
    pa, pb = {p: (y, e) for p, y, e in a}, {p: (y, e) for p, y, e in b}
    both = sorted(set(pa) & set(pb))
    common = [p for p in both if not (pa[p][0] == pb[p][0] and pa[p][0] in (0.0, 1.0))]
    if not common:
        return None, None, None
    diff = [pa[p][0] - pb[p][0] for p in common]
    errs = [math.hypot(pa[p][1], pb[p][1]) or 1e-3 for p in common]
    x, e = crossing(common, diff, errs, 0.0)
    if x is not None:
        return x, e, None
    # Below the threshold the small system percolates more often (diff > 0), above it less.
    def phi_text(x):
        return "%.2f" % x if round(x, 2) == x else "%g" % x
    # The other side of the bracket: the nearest density beyond it where neither size
    # percolates (below) or both always do (above), if one was measured.
    if all(d < 0 for d in diff):
        below = [p for p in both if p < common[0] and pa[p][0] == pb[p][0] == 0.0]
        return None, None, ("(%s, %s)" % (phi_text(below[-1]), phi_text(common[0]))) if below else ("< " + phi_text(common[0]))
    above = [p for p in both if p > common[-1] and pa[p][0] == pb[p][0] == 1.0]
    return None, None, ("(%s, %s)" % (phi_text(common[-1]), phi_text(above[0]))) if above else ("> " + phi_text(common[-1]))


def dem_thresholds():
    """Threshold mu per (phi, damping): the smallest mu at which at least half the seeds are
    jammed (the rule of plot_fig4.py), from the DEM states' recorded verdicts: dem-friction's,
    the clock verdict of config/reference.yaml (dem.verdict; its static verdicts at N = 2000
    are bench/fig4-static-verdict.sh's, validation/n2000/fig4_*.tsv)."""
    try:
        import h5py
    except ImportError:
        return []
    runs = {}
    for path in glob.glob(os.path.join(RES, "shear", point(N, "*", DG_CONT, "*", "*"), "seed~*.h5md")):
        phi, mu, z = re.search(r"phi~([0-9.]+)/dgamma~[^/]+/mu~([^/]+)/damping~([^/]+)/", path).groups()
        if mu == "0":
            continue
        with h5py.File(path, "r") as f:
            prov = json.loads(f["parameters/provenance"][()])
        rec = [r for r in prov if r.get("tool") == "dem-friction"][-1]
        runs.setdefault((phi, z), {}).setdefault(mu, []).append(rec["result"]["work"]["verdict"] == "jammed")
    rows = []
    for (phi, z), by_mu in sorted(runs.items(), key=lambda kv: (float(kv[0][1]), float(kv[0][0]))):
        mus = sorted(by_mu, key=float)
        jam = [m for m in mus if sum(by_mu[m]) >= 0.5 * len(by_mu[m])]
        rows.append({"quantity": "threshold mu, phi = %s, zeta_n = %s" % (phi, z), "paper": "",
                     "ours": jam[0] if jam else ">%s" % mus[-1], "ours_err": "",
                     "verdict": "bracket %s (mu tried: %s; seeds jammed by the clock verdict: %s)" % (
                         "(%s, %s]" % (mus[mus.index(jam[0]) - 1] if mus.index(jam[0]) else "0", jam[0]) if jam else "none",
                         " ".join(mus), " ".join("%d/%d" % (sum(by_mu[m]), len(by_mu[m])) for m in mus))})
    return rows


def gofr_power_law(path):
    """gofr on every finished steady state (all snapshots, errors over seeds) at both d_gamma."""
    rows = []
    for dg in (DGAMMA, DG_CONT):
        for phi in densities(N, dg):
            files = sorted(glob.glob(os.path.join(RES, "shear", point(N, phi, dg), "seed~*.h5md")))
            if len(files) < 2:
                continue
            run = subprocess.run([GOFR, "--log-bins", "--find-tol", "--format", "json", "-o", os.devnull] + files,
                                 capture_output=True, text=True, check=True)
            e = json.loads(run.stderr.strip().splitlines()[-1])["error"]
            w = json.loads(run.stderr.strip().splitlines()[-1])["work"]
            rows.append({"phi": phi, "dgamma": dg, "n": N, "seeds": len(files), "configs": w["frames"],
                         "gamma": -e["tol_power_law_exponent"], "gamma_err": e["tol_power_law_exponent_err"],
                         "tol_from_gofr": e["tol"] if e["tol_found"] else float("nan")})
    write_csv(path, ["phi", "dgamma", "n", "seeds", "configs", "gamma", "gamma_err", "tol_from_gofr"], rows, 4,
              key=["phi", "dgamma", "n"])
    return rows


def steady_strain(path, window=0.02, levels=(("contact_number_geometric", 0.98), ("shear_stress_before", 0.95))):
    """SI Fig. 1: where each quantity, averaged over seeds in windows of `window` strain, first
    reaches `level` of its plateau (its mean over the last half of the run)."""
    import h5py
    import numpy as np
    rows = []
    for phi in densities(N, DGAMMA):
        files = sorted(glob.glob(os.path.join(RES, "shear", point(N, phi, DGAMMA), "seed~*.h5md")))
        if not files:
            continue
        row = {"phi": phi, "n": N, "seeds": len(files)}
        for name, level in levels:
            curves = []
            for path_h5 in files:
                with h5py.File(path_h5, "r") as f:
                    t, v = f["series/%s/time" % name][:], f["series/%s/value" % name][:]
                edges = np.arange(0, t[-1] + window / 2, window)
                idx = np.digitize(t, edges) - 1
                curves.append(np.bincount(idx, v, len(edges)) / np.maximum(np.bincount(idx, None, len(edges)), 1))
            k = min(len(c) for c in curves)
            mean = np.mean([c[:k] for c in curves], axis=0)
            centre = edges[:k] + window / 2
            plateau = mean[centre >= centre[-1] / 2].mean()
            reached = np.nonzero(mean >= level * plateau)[0]
            key = "Z" if name.startswith("contact") else "stress"
            row[key + "_plateau"] = float(plateau)
            row["strain_" + key] = float(centre[reached[0]]) if len(reached) else float("nan")
            row[key + "_peak_over_plateau"] = float(mean.max() / plateau)
        rows.append(row)
    write_csv(path, ["phi", "n", "seeds", "strain_Z", "Z_plateau", "Z_peak_over_plateau", "strain_stress",
                     "stress_plateau", "stress_peak_over_plateau"], rows, 4, key=["phi", "n"])
    return rows


def percolation_table(path):
    """Every per-point percolation probability (Fig. 3d, SI Fig. 6, Fig. 3d at the continued step)."""
    rows = []
    for rule, dg in [("z6", DGAMMA), ("stable4", DGAMMA), ("z6", DG_CONT)]:
        for n, pts in sorted(percolation_curves(rule, dg).items()):
            rows += [{"rule": rule, "dgamma": dg, "n": n, "phi": "%g" % phi, "probability": y, "probability_err": e}
                     for phi, y, e in pts]
    return write_csv(path, ["rule", "dgamma", "n", "phi", "probability", "probability_err"], rows, 4,
                     key=["rule", "dgamma", "n", "phi"])


def freevol_tail(path):
    """The free-volume tail exponent per density (freevol's P(v_f) over all snapshots) and of
    the LS-jammed packings (results/jammed)."""
    sources = [(phi, os.path.join(RES, "analysis", point(N, phi, DGAMMA), "freevol.csv")) for phi in densities(N, DGAMMA)]
    sources.append(("jammed", os.path.join(RES, "jammed", "N" + N, "freevol.csv")))
    rows = []
    for phi, src in sources:
        if not os.path.exists(src):
            continue
        lines = open(src).read().splitlines()
        head = json.loads(lines[1][2:]) if len(lines) > 1 and lines[1].startswith("# {") else {}
        bins = list(csv.DictReader(l for l in lines if not l.startswith("#")))
        fit = powerlaw.tail_exponent(bins)
        # The window's two halves (in decades) on their own: how far the tail is from straight,
        # a systematic error the statistical one does not contain.
        mid = math.sqrt(fit.v_lo * fit.v_hi)
        lower, upper = powerlaw.tail_exponent(bins, fit.v_lo, mid), powerlaw.tail_exponent(bins, mid, fit.v_hi)
        rows.append({"phi": phi if phi != "jammed" else "jammed %.4f" % head.get("phi", float("nan")),
                     "samples": head.get("samples", ""), "alpha": fit.exponent, "alpha_err": fit.error,
                     "alpha_lower_half": lower.exponent, "alpha_upper_half": upper.exponent,
                     "bins": fit.bins, "v_lo": fit.v_lo, "v_hi": fit.v_hi, "chi2_reduced": fit.chi2_reduced})
    write_csv(path, ["phi", "samples", "alpha", "alpha_err", "alpha_lower_half", "alpha_upper_half", "bins",
                     "v_lo", "v_hi", "chi2_reduced"], rows, 4, key=["phi"])


def main():
    gofr_power_law(os.path.join(OUT, "gofr_power_law.csv"))
    freevol_tail(os.path.join(OUT, "freevol_tail.csv"))
    perc = percolation_table(os.path.join(OUT, "percolation.csv"))
    steady_strain(os.path.join(OUT, "steady_strain.csv"))
    t1 = table1(DGAMMA, os.path.join(OUT, "table1.csv"))
    table1(DG_CONT, os.path.join(OUT, "table1_dg1e-5.csv"))
    rows = []
    ok = [r for r in t1 if r["Z"] == r["Z"]]
    if len(ok) >= 2:
        x, e = crossing([float(r["phi"]) for r in ok], [r["Z"] for r in ok], [r["Z_err"] for r in ok], 4.0)
        rows.append({"quantity": "phi where <Z> = 4 (isostatic for infinite friction)", "paper": 0.55,
                     "ours": x, "ours_err": e, "verdict": verdict("0.55", x, e)})
        for r in t1:
            p = PAPER_T1.get(r["phi"])
            if p:
                rows.append({"quantity": "<Z> at phi = %s" % r["phi"], "paper": float(p["Z"]), "ours": r["Z"],
                             "ours_err": r["Z_err"], "verdict": verdict(p["Z"], r["Z"], r["Z_err"])})
    for rule, paper, label, dg in [("z6", "0.585", "Z >= 6", None), ("stable4", "0.53", "D + 1 = 4 (not in a half space)", None),
                                   ("z6", "0.585", "Z >= 6 at d_gamma = %s (continued states)" % DG_CONT, DG_CONT)]:
        x, e, bound = percolation_threshold(rule, dg, perc if MERGE else None)
        if dg and x is None and bound is None:
            continue   # no continued states at two sizes
        if bound:
            if bound[0] == "(":
                lo, hi = (float(v) for v in bound[1:-1].split(","))
                agrees = lo < float(paper) < hi
            else:
                lo_hi = float(bound[2:])
                agrees = (float(paper) < lo_hi) if bound[0] == "<" else (float(paper) > lo_hi)
            v = "bound only (no crossing among the densities where P is not 0 or 1 at both N): %s" % (
                "consistent" if agrees else "disagrees, the paper's %s lies %s" % (paper, "outside it" if bound[0] == "(" else "on the other side"))
            rows.append({"quantity": "percolation threshold of %s spheres (crossing of the smallest and largest N)" % label,
                         "paper": float(paper), "ours": bound, "ours_err": None, "verdict": v})
            continue
        rows.append({"quantity": "percolation threshold of %s spheres (crossing of the smallest and largest N)" % label,
                     "paper": float(paper), "ours": x, "ours_err": e, "verdict": verdict(paper, x, e)})
    rows += dem_thresholds()
    thresholds = os.path.join(OUT, "thresholds.csv")
    if MERGE and os.path.exists(thresholds):   # e.g. threshold mu at densities this run has no DEM for
        have = {r["quantity"] for r in rows}
        rows += [r for r in csv.DictReader(open(thresholds)) if r["quantity"] not in have]
    with open(thresholds, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["quantity", "paper", "ours", "ours_err", "verdict"])
        w.writeheader()
        for r in rows:
            w.writerow({k: ("%.6g" % v if isinstance(v, float) else ("" if v is None else v)) for k, v in r.items()})
    for name in ["grid.csv", "summary.md", "table1.md", "fig3b.csv", "fig3b_summary.csv", "fig3d.csv", "fig3d_continued.csv", "si_fig6.csv", "fig3c.csv", "fig4.csv", "fig4_iso.csv", "fig4_solvent.csv",
                 "si_fig7.csv"]:
        if os.path.exists(os.path.join(RES, name)) and not (MERGE and os.path.exists(os.path.join(OUT, name))):
            shutil.copy(os.path.join(RES, name), os.path.join(OUT, name))
    for png in glob.glob(os.path.join(RES, "figures", "*.png")) + glob.glob(os.path.join(RES, "figures", "*.csv")):
        dest = os.path.join(OUT, "figures", os.path.basename(png))
        if not (MERGE and os.path.exists(dest)):
            shutil.copy(png, dest)
    cost = {}
    for path in glob.glob("benchmarks/**/*.tsv", recursive=True):
        if "n~2000" not in path and "N2000" not in path and "n~500" not in path and "n~1000" not in path \
                and "N500" not in path and "N1000" not in path:
            continue
        try:
            s = float(list(csv.DictReader(open(path), delimiter="\t"))[-1]["s"])
        except (KeyError, ValueError, IndexError):
            continue
        rule = path.split(os.sep)[1]
        c = cost.setdefault(rule, [0, 0.0])
        c[0] += 1
        c[1] += s
    cost_csv = os.path.join(OUT, "cost.csv")
    if MERGE and os.path.exists(cost_csv):   # the earlier run directories' jobs, plus this one's
        for r in csv.DictReader(open(cost_csv)):
            if r["rule"] != "total":
                c = cost.setdefault(r["rule"], [0, 0.0])
                c[0] += int(r["jobs"])
                c[1] += float(r["seconds"])
    with open(cost_csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["rule", "jobs", "seconds", "core_hours"])
        for rule, (k, s) in sorted(cost.items(), key=lambda kv: -kv[1][1]):
            w.writerow([rule, k, "%.0f" % s, "%.2f" % (s / 3600)])
        tot = sum(s for _, s in cost.values())
        w.writerow(["total", sum(k for k, _ in cost.values()), "%.0f" % tot, "%.2f" % (tot / 3600)])
    print("collect_reference: %d Table I rows, %d threshold rows, %.1f core-hours of finished jobs -> %s"
          % (len(t1), len(rows), sum(s for _, s in cost.values()) / 3600, OUT), file=sys.stderr)


main()
