#!/usr/bin/python3
"""Run summary and cost estimate.

1. Our Table I against the paper's (from results/table1.csv: each entry with its standard
   error, the deviation in units of that error, and the number of configurations).
   Then whether the analysed part of each shear run is steady (its two halves compared).
2. The measured rule benchmarks (benchmarks/**/*.tsv: core-seconds per job, Snakemake's cpu_time
   where recorded, else the wall time) summed per rule.
3. The estimated core-hours of a target config (config/paper.yaml) from those benchmarks.
   Cost model, per job of the target DAG (one core per job; every rule is single-threaded):
     fluid (MC)   t(phi) * (N'/N) * (equil'+sweeps')/(equil+sweeps)  [MC sweeps cost ~ N]
     jammed, LS-route fluid, ls_jam   t * (N'/N)  (ls_jam: a rate not measured scales as 1/rate
                  from the slowest measured rate)
     shear, strain_series, refine   t_per_step(phi) * (N'/N)^1.1 * steps'   [AQS: ~112 force
                  evaluations per step at N = 500 .. 32000 and ~N per evaluation, so ~N^1.1 from
                  bench/RESULTS.md; a d_gamma not measured takes the per-step cost of the
                  smallest measured one]
     analyses     t(phi) * (N'/N) * (configurations'/configurations)
     dem          t * (N'/N) * (time'/time)   [DEM: steps ~ time, each ~N]
   A density not measured takes the nearest measured one. The estimate is only as good as the
   benchmarks: measure at a larger N for a better one (the N-scaling dominates the error).
   Several benchmark directories (--benchmarks/--measured-config pairs), and several N in one:
   each row is scaled from the N nearest the N it is for (log N), so Fig. 3d's N = 5000 from
   N = 2000 and its N = 256 from N = 500 if measured. Rules no directory has measured (at N =
   2000 so far: DEM, LS jamming, refinement, Fig. 1, the analyses but fabric) take the
   bench/RESULTS.md figures at N = 2000 (RESULTS_N2000; the column "from" says which).
Run by the workflow's rule summary, or alone:
  scripts/estimate_cost.py --benchmarks benchmarks --measured-config config/config.yaml \
      [--benchmarks DIR2 --measured-config CFG2 ...] \
      --config config/paper.yaml [--table1 results/table1.csv] [-o summary.md] [--csv bench.csv]
  e.g. from the N = 2000 reference run: --benchmarks /work/ref/benchmarks --measured-config
  /work/ref/config/reference.yaml
"""
import argparse
import collections
import csv
import glob
import math
import os
import re
import sys

import yaml

AQS_EXP = 1.1

SCHEMA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "config", "schema.yaml")


def schema_default(section, key):
    """The default of config section.key, from config/schema.yaml: the one place defaults are
    written (Snakemake fills them in when it validates; this script reads configs unvalidated)."""
    with open(SCHEMA) as f:
        return yaml.safe_load(f)["properties"][section]["properties"][key]["default"]


def read_benchmarks(root):
    """{rule: [(n, path-derived keys, seconds)]} from benchmarks/<rule>/...tsv. Two path styles:
    grid states and points (n~256/phi~0.58/.../seed~1[/rate~0.1|/dg~1e-5][/fabric]) and the
    layout the initial states had before 0.3 (N256/phi0.58_seed1; scripts/migrate-paths.py)."""
    out = collections.defaultdict(list)
    for path in glob.glob(os.path.join(root, "**", "*.tsv"), recursive=True):
        rel = os.path.relpath(path, root)
        m = re.match(r"(\w+)/(?:N(\d+)|n~(\d+))/(.*)\.tsv$", rel)
        if not m:
            continue
        group, n, rest = m.group(1), int(m.group(2) or m.group(3)), m.group(4)
        try:
            rows = list(csv.DictReader(open(path), delimiter="\t"))
            s = job_seconds(rows[-1])
        except (KeyError, ValueError, IndexError):
            continue
        if "~" in rest:
            keys = dict(re.findall(r"([a-z]+)~([^/_]+)", rest))
        elif group in GRID_GROUPS:
            continue   # a stale file of the layout before the grid: its job is the grid-layout one
        else:
            keys = dict(re.findall(r"(phi|seed|rate|dg|gamma)([0-9.e-]+?)(?=_|/|$)", rest))
        if group == "analysis":
            rule = os.path.basename(rest) if "~" in rest else rest.split("_")[-1]
        elif group == "strain":
            rule = "strain_freevol" if rest.endswith("freevol") else "strain_series"
        elif group == "fluid" and "phi" in keys:
            rule = "fluid"
        else:
            rule = group
        if "dg" in keys:
            keys["dg"] = canon(keys["dg"])
        if group == "shear" and keys.get("dgamma") and measured_dgamma is not None \
                and canon(keys["dgamma"]) != canon(measured_dgamma):
            rule = "shear (points)"   # extra grid points at another strain step: not the main recipe
        out[rule].append((n, keys, s))
    return out


def job_seconds(row):
    """Core-seconds of one job: Snakemake's cpu_time (user + system of the job's processes) when
    recorded, else the wall time. On a shared machine the wall time counts the waits for a core
    (the N = 2000 reference jobs ran at 20-90 % of a core), the CPU time does not; it misses
    at most one sampling interval of the job (1 s in its first 30 s, then 30 s)."""
    cpu = row.get("cpu_time")
    try:
        if cpu not in (None, "", "-") and float(cpu) > 0:
            return float(cpu)
    except ValueError:
        pass
    return float(row["s"])


GRID_GROUPS = {"shear", "analysis", "lsjam", "refine", "contacts", "dem"}   # benchmark dirs in the grid layout


def canon(x):
    """One spelling per strain step ("5e-05", "5e-5" and "5.0e-5" are one)."""
    return "%.12g" % float(x)


measured_dgamma = None


def fmt_phi(phi):
    """A density as the paths spell it (rules/config.smk): "0.50", "0.61", "0.627"."""
    return ("%.6f" % float(phi)).rstrip("0").ljust(4, "0")


def fmt_dg(x):
    """A strain step as the paths spell it: "5e-5", "2.5e-5"."""
    m, e = ("%.12e" % float(x)).split("e")
    return "%se%d" % (m.rstrip("0").rstrip("."), int(e))


def mean(xs):
    return sum(xs) / len(xs) if xs else float("nan")


def nearest(d, phi):
    """Value of dict d (keys: density strings) at the density nearest phi."""
    k = min(d, key=lambda p: (abs(float(p) - float(phi)), -float(p)))
    return d[k]


def per_phi(entries, key="phi"):
    by = collections.defaultdict(list)
    for _, k, s in entries:
        by[k.get(key, "?")].append(s)
    return {p: mean(v) for p, v in by.items()}


def estimate(bench_all, measured, target, n0=None):
    """Rows (rule, jobs, core-hours, how, N the row is for) for the target config: the main
    study at initial_states.n, then the extra sizes of percolation.sizes (Fig. 3d, SI Fig. 6)
    and the contact forces of Fig. 3b, all scaled from the benchmarks at N = n0 (default: the
    measured initial_states.n; a percolation size of the measured run is another n0, made with
    the same recipe)."""
    mi, ti = measured["initial_states"], target["initial_states"]
    n0, n1 = n0 or mi["n"], ti["n"]
    bench = {k: [e for e in v if e[0] == n0] for k, v in bench_all.items()}
    r = n1 / n0
    raq = r ** AQS_EXP
    seeds = ti["seeds"]
    ls_above = float(ti.get("ls_above", schema_default("initial_states", "ls_above")))
    ls_above_measured = float(mi.get("ls_above", schema_default("initial_states", "ls_above")))
    mc = [p for p in ti["phi"] if float(p) <= ls_above]
    ls = [p for p in ti["phi"] if float(p) > ls_above]
    rows = []

    def add(rule, jobs, seconds, how, n_for=None):
        rows.append((rule, jobs, seconds / 3600.0, how, n_for or n1))

    fl = [e for e in bench.get("fluid", []) if float(e[1]["phi"]) <= ls_above_measured]
    if fl and mc:
        t = per_phi(fl)
        sw = (ti["equil_sweeps"] + ti["sweeps"]) / (mi["equil_sweeps"] + mi["sweeps"])
        add("fluid (MC)", len(mc) * seeds, sum(nearest(t, p) for p in mc) * seeds * r * sw, "t(phi) x N x sweeps")
    if ls:
        tj = mean([s for _, _, s in bench.get("jammed", [])]) if bench.get("jammed") else 1.0
        add("jammed", seeds, tj * r * seeds, "t x N")
        flls = [e[2] for e in bench.get("fluid", []) if float(e[1]["phi"]) > ls_above_measured]
        add("fluid (LS route)", len(ls) * seeds, (mean(flls) if flls else 0.1) * r * len(ls) * seeds, "t x N")

    ms, ts = measured["shear"], target["shear"]
    steps0, steps1 = ms["strain"] / ms["dgamma"], ts["strain"] / ts["dgamma"]
    sh = per_phi(bench.get("shear", []))
    if sh:
        per_step = {p: t / steps0 for p, t in sh.items()}
        # shear.restore: the archive's states cost a copy (rule restore_state), the rest an AQS run;
        # the continued steps (shear.continued) likewise, at their own strain / d_gamma.
        restore = ts.get("restore") if ts.get("restore") and int(ts["restore"]["n"]) == int(ti["n"]) else None

        def archived(p, seed, dg):
            return restore is not None and os.path.exists(os.path.join(
                restore["dir"], "phi~%s" % fmt_phi(p), "seed~%d" % seed, "dgamma~%s.h5md" % fmt_dg(dg)))
        runs = [(p, k) for p in ts["phi"] for k in range(1, seeds + 1) if not archived(p, k, ts["dgamma"])]
        add("shear", len(runs), sum(nearest(per_step, p) for p, _ in runs) * steps1 * raq,
            "t/step(phi) x N^%.1f x steps" % AQS_EXP)
        for c in ts.get("continued", []):
            runs_c = [(p, k) for p in c.get("phi", ts["phi"]) for k in range(1, seeds + 1)
                      if not archived(p, k, c["dgamma"])]
            add("shear_continue (d_gamma %s)" % fmt_dg(c["dgamma"]), len(runs_c),
                sum(nearest(per_step, p) for p, _ in runs_c) * c["strain"] / float(c["dgamma"]) * raq,
                "t/step(phi) x N^%.1f x steps (per step as at shear.dgamma)" % AQS_EXP)
        if restore is not None:
            kept = len(ts["phi"]) * seeds - len(runs) + sum(
                len(c.get("phi", ts["phi"])) * seeds for c in ts.get("continued", [])) - sum(
                1 for c in ts.get("continued", []) for p in c.get("phi", ts["phi"]) for k in range(1, seeds + 1)
                if not archived(p, k, c["dgamma"]))
            add("restore_state (%s)" % restore["dir"], kept, 0.0, "a copy of the archived state, no AQS")
        if target.get("figure1") and measured.get("figure1") and bench.get("strain_series"):
            f0, f1 = measured["figure1"], target["figure1"]
            st0 = max(float(g) for g in f0["strains"]) / ms["dgamma"]
            st1 = max(float(g) for g in f1["strains"]) / ts["dgamma"]
            t = mean([s for _, _, s in bench["strain_series"]]) / st0
            add("strain_series (Fig. 1)", seeds, t * st1 * raq * seeds, "t/step x N^%.1f x steps" % AQS_EXP)
            fv = bench.get("strain_freevol", [])
            if fv:
                add("strain analyses (Fig. 1)", 3 * len(f1["strains"]),
                    3 * mean([s for _, _, s in fv]) * r * seeds / mi["seeds"] * len(f1["strains"]),
                    "t x N x configurations (freevol; fabric, gofr alike)")
        if target.get("refine") and bench.get("refine"):
            by_dg = collections.defaultdict(list)
            msteps = {canon(s["dgamma"]): s["strain"] / float(s["dgamma"]) for s in measured.get("refine", {}).get("steps", [])}
            for _, k, s in bench["refine"]:
                if k.get("dg") in msteps:
                    by_dg[k["dg"]].append(s / msteps[k["dg"]])
            if by_dg:
                smallest = min(by_dg, key=float)
                tot = 0.0
                for s in target["refine"]["steps"]:
                    dg = canon(s["dgamma"])
                    tps = mean(by_dg[dg]) if dg in by_dg else mean(by_dg[smallest])
                    tot += tps * s["strain"] / float(dg) * raq * seeds * len(target["refine"]["phi"])
                add("refine (SI Fig. 2)", len(target["refine"]["steps"]) * len(target["refine"]["phi"]) * seeds, tot,
                    "t/step(d_gamma) x N^%.1f x steps" % AQS_EXP)
    if target.get("jamming") and bench.get("lsjam"):
        by_rate = collections.defaultdict(list)
        for _, k, s in bench["lsjam"]:
            by_rate[k.get("rate")].append(s)
        tot = 0.0
        for rate in target["jamming"]["rates"]:
            k = str(rate)
            if k in by_rate:
                t = mean(by_rate[k])
            else:
                slow = min(by_rate, key=float)
                t = mean(by_rate[slow]) * float(slow) / float(rate)
            tot += t * r * seeds * len(ts["phi"])
        add("ls_jam (Fig. 3c)", len(target["jamming"]["rates"]) * len(ts["phi"]) * seeds, tot, "t(rate) x N")
    frames0 = ms["strain"] - ms["snapshot_from"]
    frames1 = ts["strain"] - ts["snapshot_from"]
    conf = (seeds * (frames1 / ts["snapshot_every"] + 1)) / (mi["seeds"] * (frames0 / ms["snapshot_every"] + 1))
    for rule in ["fabric", "gofr", "percolate", "percolate-stable4", "freevol"]:
        t = per_phi(bench.get(rule, []))
        if t:
            add(rule, len(ts["phi"]), sum(nearest(t, p) for p in ts["phi"]) * r * conf, "t(phi) x N x configurations")
    # Fig. 3d, SI Fig. 6: the other sizes, each a fluid + shear + two percolate runs per (phi, seed).
    pphi = (target.get("percolation") or {}).get("phi", ts["phi"])
    fl_mc = per_phi(fl) if fl else {}
    per_step = {p: t / steps0 for p, t in sh.items()} if sh else {}
    for size in (target.get("percolation") or {}).get("sizes", []):
        if size == n1 or not per_step:
            continue
        rs = size / n0
        t = sum(nearest(per_step, p) for p in pphi) * steps1 * rs ** AQS_EXP * seeds
        if fl_mc:
            sw = (ti["equil_sweeps"] + ti["sweeps"]) / (mi["equil_sweeps"] + mi["sweeps"])
            t += sum(nearest(fl_mc, p) for p in pphi) * seeds * rs * sw
        for rule in ["percolate", "percolate-stable4"]:
            tp = per_phi(bench.get(rule, []))
            if tp:
                t += sum(nearest(tp, p) for p in pphi) * rs * conf
        add("Fig. 3d/SI Fig. 6 at N = %d" % size, len(pphi) * seeds * 2 + 2 * len(pphi), t,
            "fluid, shear, percolate as above at N = %d" % size, size)
    # Extra grid points (the config's `points` table): fluid (where no other row has made it)
    # and shear at the row's strain step, as above; a fabric per point is negligible.
    pts = target.get("points")
    if pts and per_step and not os.path.exists(pts):
        print("estimate_cost: warning: points table %s not found (relative to %s): extra points not costed"
              % (pts, os.getcwd()), file=sys.stderr)
    if pts and per_step and os.path.exists(pts):
        # Rows at a point of the main or percolation grid add no job (the workflow refuses extra
        # seeds there); an initial state is made once per (N, phi) for the most seeds asked.
        main_pts = {(n1, float(p), canon(ts["dgamma"])) for p in ts["phi"]} | \
            {(int(z), float(p), canon(ts["dgamma"])) for z in (target.get("percolation") or {}).get("sizes", []) for p in pphi}
        have = {(n1, float(p)) for p in ti["phi"]} | {(int(z), float(p)) for z in
                                                       (target.get("percolation") or {}).get("sizes", []) for p in pphi}
        jobs, t, fluids = 0, 0.0, {}
        for row in csv.DictReader((l for l in open(pts) if not l.startswith("#")), delimiter="\t"):
            n, phi, k = int(row["n"]), float(row["phi"]), int(row["seeds"])
            if (n, phi, canon(row["dgamma"])) in main_pts:
                continue
            t += nearest(per_step, phi) * ts["strain"] / float(row["dgamma"]) * (n / n0) ** AQS_EXP * k
            jobs += k
            fluids[(n, phi)] = max(k if (n, phi) not in have else max(0, k - seeds), fluids.get((n, phi), 0))
        sw = (ti["equil_sweeps"] + ti["sweeps"]) / (mi["equil_sweeps"] + mi["sweeps"])
        for (n, phi), k in fluids.items():   # MC-route cost also above ls_above (LS route: cheaper)
            if fl_mc and k:
                t += nearest(fl_mc, phi) * k * (n / n0) * sw
                jobs += k
        add("extra grid points (%s)" % pts, jobs, t, "t/step(phi) x N^%.1f x steps at each row's d_gamma" % AQS_EXP)
    # Fig. 4: DEM jobs, t x N x time (steps ~ time / dt). The default step shrinks with the
    # damping: per unit time ~(2.5 + 2 zeta_n) at N = 2000 (docs/tools/dem-friction.md: 2.5 s, 6 s and
    # 62 s per 100 time units at zeta_n = 0, 3, 30), so a damping not measured is scaled from
    # the nearest measured one by that law.
    dm, dt_ = measured.get("dem"), target.get("dem")
    if dm and dt_ and bench.get("dem"):
        by_z = collections.defaultdict(list)
        for _, k, s in bench["dem"]:
            by_z[float(k.get("damping", 0))].append(s)
        law = lambda z: 2.5 + 2 * z
        per_job = 0.0
        for z in dt_["damping"]:
            near = min(by_z, key=lambda m: abs(m - float(z)))
            per_job += mean(by_z[near]) * law(float(z)) / law(near)
        per_job /= len(dt_["damping"])
        jobs = len(dt_["phi"]) * len(dt_["mu"]) * len(dt_["damping"]) * min(dt_.get("seeds", seeds), seeds)
        add("dem (Fig. 4)", jobs, per_job * r * dt_["time"] / dm["time"] * jobs,
            "t(zeta_n) x N x time; zeta_n not measured: x (2.5 + 2 zeta_n)")
        mod = dt_.get("modulus")
        if mod:  # SI Fig. 7: one DEM run per applied step, per d_gamma at its phi, per seed
            z = float(mod["damping"])
            near = min(by_z, key=lambda m: abs(m - z))
            dgs = {canon(ts["dgamma"])}
            pts = target.get("points")
            if pts and os.path.exists(pts):
                for row in csv.DictReader((l for l in open(pts) if not l.startswith("#")), delimiter="\t"):
                    if int(row["n"]) == n1 and float(row["phi"]) == float(mod["phi"]) and float(row.get("mu") or 0) == 0:
                        dgs.add(canon(row["dgamma"]))
            jobs = len(mod["strain_steps"]) * len(dgs) * min(dt_.get("seeds", seeds), seeds)
            add("dem_step (SI Fig. 7)", jobs, mean(by_z[near]) * law(z) / law(near) * r * dt_["time"] / dm["time"] * jobs,
                "as dem")
    fo = target.get("forces")
    if fo and bench.get("refine"):
        done = set(target.get("refine", {}).get("phi", [])) if canon(fo["dgamma"]) in \
            [canon(x["dgamma"]) for x in target.get("refine", {}).get("steps", [])] else set()
        new = [p for p in fo["phi"] if p not in done]
        msteps = {canon(x["dgamma"]): x["strain"] / float(x["dgamma"]) for x in measured.get("refine", {}).get("steps", [])}
        if measured.get("forces"):
            msteps[canon(measured["forces"]["dgamma"])] = measured["forces"]["strain"] / float(measured["forces"]["dgamma"])
        tps = [s / msteps[k["dg"]] for _, k, s in bench["refine"] if k.get("dg") in msteps]
        if tps:
            mdg = min(msteps, key=float)
            tps_small = [s / msteps[k["dg"]] for _, k, s in bench["refine"] if k.get("dg") == mdg] or tps
            t = mean(tps_small) * fo["strain"] / float(fo["dgamma"]) * raq * seeds * len(new)
            tc = mean([s for _, _, s in bench.get("contacts", [])]) if bench.get("contacts") else 1.0
            t += tc * r * seeds * len(fo["phi"])
            add("refine + contacts (Fig. 3b)", seeds * (len(new) + len(fo["phi"])), t,
                "t/step(smallest d_gamma) x N^%.1f x steps; contacts t x N" % AQS_EXP)
    return rows


# Figures at N = 2000 from bench/RESULTS.md for rules that no benchmark directory holds (the
# N = 2000 reference run has not made them yet). Seconds on one core of the 2-core AMD EPYC.
RESULTS_N2000 = {
    # dem-friction, the paper's run (jammed, strain step 5e-5, mu = 1; 2026-12-14): s per 100 time units
    "dem_per_100": {0.0: 2.54, 3.0: 6.08, 30.0: 60.9},
    # ls-compress from the phi = 0.45 fluid to jamming (issue 15's table, 2026-12-15): s per job by rate
    "lsjam": {"0.01": 2.2, "0.001": 11.8},
    # freevol, every sphere of one N = 2000 configuration near jamming (2026-12-13): s
    "freevol_per_config": 0.73,
}


def results_md_benchmarks(bench, measured, n0):
    """Benchmarks synthesised at N = n0 (2000) for the rules missing from `bench`, in the form
    read_benchmarks gives (per job of the measured config): DEM and LS jamming from the
    RESULTS_N2000 figures; the AQS rules (Fig. 1 series, refinement: a smaller step needs fewer
    evaluations, so this is an upper bound) at the measured shear cost per step; percolate,
    percolate-stable4, gofr, contacts (one neighbour pass per configuration) at fabric's cost
    per configuration; freevol at its per-configuration figure."""
    out = collections.defaultdict(list)
    ms, mi = measured["shear"], measured["initial_states"]
    sh = per_phi([e for e in bench.get("shear", []) if e[0] == n0])
    fab = per_phi([e for e in bench.get("fabric", []) if e[0] == n0])
    if not sh:
        return out
    steps0 = ms["strain"] / ms["dgamma"]
    frames0 = ms["strain"] - ms["snapshot_from"]
    configs0 = mi["seeds"] * (frames0 / ms["snapshot_every"] + 1)
    dm = measured.get("dem")
    if dm and not bench.get("dem"):
        for z, t in RESULTS_N2000["dem_per_100"].items():
            out["dem"].append((n0, {"damping": z}, t * dm["time"] / 100.0))
    if not bench.get("lsjam"):
        for rate, t in RESULTS_N2000["lsjam"].items():
            out["lsjam"].append((n0, {"rate": rate}, t))
    f1 = measured.get("figure1")
    if f1 and not bench.get("strain_series"):
        st0 = max(float(g) for g in f1["strains"]) / ms["dgamma"]
        out["strain_series"].append((n0, {"phi": f1["phi"]}, nearest(sh, f1["phi"]) / steps0 * st0))
        out["strain_freevol"].append((n0, {"phi": f1["phi"]}, RESULTS_N2000["freevol_per_config"] * mi["seeds"]))
    ref = measured.get("refine")
    if ref and not bench.get("refine"):
        t = mean([nearest(sh, p) for p in ref["phi"]]) / steps0
        for st in ref["steps"]:
            out["refine"].append((n0, {"dg": canon(st["dgamma"])}, t * st["strain"] / float(st["dgamma"])))
    for rule in ["percolate", "percolate-stable4", "gofr"]:
        if fab and not bench.get(rule):
            out[rule] = [(n0, {"phi": p}, t) for p, t in fab.items()]
    if fab and not bench.get("contacts"):
        out["contacts"].append((n0, {}, mean(list(fab.values())) / configs0))
    if not bench.get("freevol"):
        out["freevol"] = [(n0, {"phi": p}, RESULTS_N2000["freevol_per_config"] * configs0) for p in sh]
    return out


def estimate_all(sources, target):
    """Rows (rule, jobs, core-hours, how, measured at) for the target: each row scaled from the
    benchmarks at the N nearest (in log N; a tie: the larger) to the N the row is for, over
    every source (benchmark directory + its config) and every N in it; a row that no
    benchmark gives comes from the bench/RESULTS.md figures at N = 2000 (results_md_benchmarks)
    with the recipe of the source measured nearest N = 2000."""
    cand = collections.OrderedDict()
    for bench, measured, name in sources:
        for n0 in sorted({e[0] for v in bench.values() for e in v}):
            for row in estimate(bench, measured, target, n0):
                cand.setdefault(row[0], []).append((abs(math.log(n0 / row[4])), -n0, row,
                                                    "%s, N = %d" % (name, n0)))
    if sources:
        bench, measured, name = min(sources, key=lambda s: min(
            [abs(math.log(e[0] / 2000.0)) for v in s[0].values() for e in v] or [1e9]))
        ns = sorted({e[0] for e in bench.get("shear", [])}, key=lambda n: abs(math.log(n / 2000.0)))
        if ns:
            extra = results_md_benchmarks(bench, measured, ns[0])
            merged = collections.defaultdict(list, {k: list(v) for k, v in bench.items()})
            for k, v in extra.items():
                merged[k] = merged[k] + v
            for row in estimate(merged, measured, target, ns[0]):
                if row[0] not in cand:
                    cand[row[0]] = [(0, 0, row, "bench/RESULTS.md figures at N = %d, %s's recipe" % (ns[0], name))]
    out = []
    for rule, c in cand.items():
        _, _, row, src = min(c, key=lambda x: (x[0], x[1]))
        out.append(row[:4] + (src,))
    return out


def table1_section(path):
    rows = list(csv.DictReader(open(path)))
    out = ["## Table I: ours against the paper's", "",
           "Ours: N = %s, %s seeds; mean over the configurations (seeds x steady snapshots) +- the larger of the "
           "standard error over all configurations (optimistic: snapshots of one run are correlated) and that of "
           "the seed means (independent, few); paper: N = 2000, 50-70 configurations. dev = (ours - paper) / error."
           % (rows[0]["n"] if rows else "?", rows[0].get("seeds", "?") if rows else "?"), "",
           "| phi | configs | <Z> | paper | dev | Q6 | paper | rattlers | paper | dev | <Z_NR> | paper | dev |",
           "|---|---:|---|---:|---:|---|---:|---|---:|---:|---|---:|---:|"]
    worst = []
    for r in rows:
        cells = [r["phi"], r["configurations"]]
        for q in ["Z", "Q6", "rattler_fraction", "Z_non_rattler"]:
            v, e, p = float(r[q]), float(r[q + "_err"]), float(r["paper_" + q])
            cells += ["%.3f +- %.3f" % (v, e), "%.3f" % p]
            if q != "Q6":
                d = (v - p) / e if e > 0 else float("nan")
                cells.append("%+.1f" % d)
                if not math.isnan(d):
                    worst.append((abs(d), q, r["phi"], v - p))
        out.append("| " + " | ".join(cells) + " |")
    out.append("")
    if worst:
        worst.sort(reverse=True)
        d, q, phi, diff = worst[0]
        out.append("Largest deviation: %s at phi = %s, %+.3f (%.1f standard errors). Q6 is not compared in units "
                   "of the error: at small N it is dominated by the N^-1/2 noise floor of a disordered packing." % (q, phi, diff, d))
        out.append("")
    return out


def block_mean(x, blocks=10):
    """Mean and standard error from `blocks` contiguous block means (correlated series)."""
    k = len(x) // blocks
    if k == 0:
        return float("nan"), float("nan")
    b = [sum(x[i * k:(i + 1) * k]) / k for i in range(blocks)]
    m = sum(b) / blocks
    return m, math.sqrt(sum((v - m) ** 2 for v in b) / (blocks - 1) / blocks)


def steady_section(states, since):
    """Is the analysed part of each shear run (strain >= since) steady? Per grid point: how many
    runs the tool's own steady-state rule accepted (aqs-shear provenance), and the drift of
    Z_geometric and of the stress before minimisation between the two halves of the analysed
    window, in units of the combined block error, pooled over seeds."""
    import json
    import h5py
    by_point = collections.OrderedDict()
    for path in states:
        point = os.path.dirname(path).split("results/shear/")[-1]
        with h5py.File(path, "r") as f:
            prov = json.loads(f["parameters/provenance"][()])
            rec = [r for r in prov if r.get("tool") == "aqs-shear"][-1]
            reached = rec["result"]["error"]["steady_state"]["reached"]
            out = {"reached": reached}
            for q in ["contact_number_geometric", "shear_stress_before"]:
                g = f["series"] if "series" in f else f["observables"]   # /series since 0.2
                t = g["%s/time" % q][...]
                v = g["%s/value" % q][...]
                w = v[t >= since - 1e-12]
                h = len(w) // 2
                out[q] = (block_mean(list(w[:h])), block_mean(list(w[h:])))
        by_point.setdefault(point, []).append(out)
    lines = ["## Steady state of the sheared states", "",
             "Analysed window: strain >= %g. 'rule': runs that aqs-shear's steady-state rule accepted (windows of "
             "0.25 strain agreeing within 3 sqrt(2) x the smaller block error, twice in a row). Halves: means over "
             "seeds of the first and second half of the window; drift = (second - first) / combined error." % since, "",
             "| point | runs | rule | Z_geom first | Z_geom second | drift | stress first | stress second | drift |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    worst = 0.0
    for point, runs in by_point.items():
        cells = [point.replace("/mu~0/damping~0", ""), str(len(runs)), str(sum(r["reached"] for r in runs))]
        for q, f in [("contact_number_geometric", "%.3f"), ("shear_stress_before", "%.3e")]:
            a = [r[q][0] for r in runs]
            b = [r[q][1] for r in runs]
            ma, mb = mean([x[0] for x in a]), mean([x[0] for x in b])
            ea = math.sqrt(sum(x[1] ** 2 for x in a)) / len(a)
            eb = math.sqrt(sum(x[1] ** 2 for x in b)) / len(b)
            e = math.hypot(ea, eb)
            d = (mb - ma) / e if e > 0 else float("nan")
            if not math.isnan(d):
                worst = max(worst, abs(d))
            cells += [f % ma, f % mb, "%+.1f" % d]
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "Largest drift: %.1f combined errors (|drift| > 3 means the window is not yet steady, or the "
              "block errors underestimate correlations)." % worst, ""]
    return lines


def main(a, measured):
    """measured: the config of the first benchmark directory (a.benchmarks: one directory or a
    list; a.measured_configs: the configs of the others, in order)."""
    global measured_dgamma
    dirs = [a.benchmarks] if isinstance(a.benchmarks, str) else list(a.benchmarks)
    configs = [measured] + [yaml.safe_load(open(c)) for c in getattr(a, "measured_configs", [])[1:]]
    if len(configs) != len(dirs):
        raise SystemExit("estimate_cost: %d benchmark directories but %d measured configs" % (len(dirs), len(configs)))
    sources = []
    for d, cfg in zip(dirs, configs):
        measured_dgamma = cfg["shear"]["dgamma"]
        sources.append((read_benchmarks(d), cfg, d))
    measured_dgamma = measured["shear"]["dgamma"]
    bench = sources[0][0]
    target = yaml.safe_load(open(a.config))
    lines = ["# Study summary", ""]
    if a.table1:
        lines += table1_section(a.table1)
    if getattr(a, "states", None):
        lines += steady_section(a.states, measured["shear"]["snapshot_from"])
    lines += ["## Measured rule benchmarks (this run)", "",
              "N = %s, %s seeds; core-seconds per job from Snakemake's benchmark: files (cpu_time where recorded, "
              "else the wall time, which on a shared machine runs high)." % (
                  measured["initial_states"]["n"], measured["initial_states"]["seeds"]), "",
              "| rule | jobs | total s | mean s | max s |", "|---|---:|---:|---:|---:|"]
    rows = []
    for rule in sorted(bench):
        ss = [s for _, _, s in bench[rule]]
        rows.append({"rule": rule, "jobs": len(ss), "total_s": sum(ss), "mean_s": mean(ss), "max_s": max(ss)})
        lines.append("| %s | %d | %.1f | %.2f | %.2f |" % (rule, len(ss), sum(ss), mean(ss), max(ss)))
    total = sum(r["total_s"] for r in rows)
    lines += ["", "Total: %.1f core-seconds (%.3f core-hours)." % (total, total / 3600), ""]
    est = estimate_all(sources, target)
    lines += ["## Estimated cost of %s" % a.config, "",
              "N = %d, %d seeds; one core per job. Model (scripts/estimate_cost.py docstring): scaled from the "
              "benchmarks at the nearest N (column 'from')." % (target["initial_states"]["n"], target["initial_states"]["seeds"]), "",
              "| rule | jobs | core-hours | scaling | from |", "|---|---:|---:|---|---|"]
    for rule, jobs, ch, how, src in est:
        lines.append("| %s | %d | %.1f | %s | %s |" % (rule, jobs, ch, how, src))
    tot = sum(e[2] for e in est)
    big = max(est, key=lambda e: e[2]) if est else None
    lines += ["", "**Total: about %.0f core-hours**%s" % (
        tot, "; the largest item is %s (%.0f core-hours, %.2f h per job on one core)." % (
            big[0], big[2], big[2] / max(1, big[1])) if big else "."), ""]
    text = "\n".join(lines) + "\n"
    (open(a.output, "w") if a.output != "-" else sys.stdout).write(text)
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=["rule", "jobs", "total_s", "mean_s", "max_s"])
            w.writeheader()
            w.writerows(rows)


if __name__ == "__main__" and "snakemake" not in globals():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--benchmarks", action="append",
                    help="benchmark directory (default benchmarks); repeat for several, each with its --measured-config")
    ap.add_argument("--measured-config", action="append",
                    help="config the benchmarks were measured with (default config/config.yaml), one per --benchmarks")
    ap.add_argument("--config", default="config/paper.yaml", help="config to estimate")
    ap.add_argument("--table1", help="results/table1.csv of the run")
    ap.add_argument("--csv", help="also write the benchmark table as CSV")
    ap.add_argument("-o", "--output", default="-")
    a = ap.parse_args()
    a.benchmarks = a.benchmarks or ["benchmarks"]
    a.measured_configs = a.measured_config or ["config/config.yaml"]
    main(a, yaml.safe_load(open(a.measured_configs[0])))
elif "snakemake" in globals():
    a = argparse.Namespace(benchmarks="benchmarks", config=snakemake.input.paper_config, table1=snakemake.input.table,
                           csv=snakemake.output.bench, output=snakemake.output.md, states=list(snakemake.input.states))
    main(a, snakemake.config)
