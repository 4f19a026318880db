#!/usr/bin/python3
"""aqs-shear benchmarks (issue 4), printed as Markdown tables for bench/RESULTS.md.

1. Side by side with LAMMPS (scripts/lammps_aqs.py): the same start configuration
   (N = 2000, phi = 0.58, sheared to steady state), the same d_gamma = 5e-5 and the same
   tolerance (|F|_2 <= 1e-10), STEPS steps, REPEATS runs each, alternating, medians.
2. One force evaluation (bin/bench-force-eval) and the cost per AQS evaluation against N.
3. The accuracy knobs: --ftol and --dgamma against run time; the error is the change of
   the mean stress (before minimisation) and mean geometric Z over the same strain window
   relative to the tightest setting.

Environment: STEPS (400), REPEATS (3), NS ("500 2000 8000 32000"), QUICK=1 for a smoke run.
Inputs are made once under benchmarks/inputs/ (the N = 2000 start takes ~10 minutes).
"""
import json
import os
import statistics
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
WORK = os.path.join(ROOT, "benchmarks", "aqs")
INPUTS = os.path.join(ROOT, "benchmarks", "inputs")
QUICK = os.environ.get("QUICK") == "1"
STEPS = int(os.environ.get("STEPS", "40" if QUICK else "400"))
REPEATS = int(os.environ.get("REPEATS", "1" if QUICK else "3"))
NS = [int(x) for x in os.environ.get("NS", "500 2000" if QUICK else "500 2000 8000 32000").split()]


def run(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        sys.exit("bench-aqs: %s failed:\n%s" % (" ".join(cmd), p.stderr[-3000:]))
    return p


def summary(p):
    return json.loads(p.stderr.strip().splitlines()[-1])


def aqs(args, out):
    return summary(run([os.path.join(BIN, "aqs-shear"), "--reproducible", *args, "-o", out]))


def random_start(n, phi, path):
    """Random centres at phi, minimised: a soft-sphere start for the cost-against-N runs."""
    if os.path.exists(path):
        return path
    xyz = path + ".xyz"  # scripts/random_centres.py with seed n
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "random_centres.py"), str(n), repr(phi), str(n), xyz],
                   check=True)
    aqs(["--strain", "0.05", xyz], path)  # some shear: contacts like a sheared state
    os.remove(xyz)
    return path


def main_start():
    os.makedirs(INPUTS, exist_ok=True)
    hs = os.path.join(INPUTS, "hs-n2000-phi0.58.h5")
    start = os.path.join(INPUTS, "sheared-n2000-phi0.58.h5")
    if not os.path.exists(hs):
        run([os.path.join(BIN, "gen-hs"), "-n", "2000", "--phi", "0.58", "--seed", "1", "--sweeps", "200", "-o", hs])
    if not os.path.exists(start):
        aqs(["--strain", "1.5", hs], start)
    return start


def side_by_side(start):
    strain = repr(STEPS * 5e-5)
    ours, theirs = [], []
    for r in range(REPEATS):
        s = aqs(["--dgamma", "5e-5", "--strain", strain, "--ftol", "1e-10", start], os.path.join(WORK, "ours.h5"))
        ours.append((s["wall_s"], s["work"]["evaluations"]))
        p = run([os.path.join(ROOT, "scripts", "lammps_aqs.py"), start, "--dgamma", "5e-5", "--steps", str(STEPS),
                 "--ftol", "1e-10", "--out", os.path.join(WORK, "lammps.csv")])
        j = json.loads(p.stdout.strip().splitlines()[-1])
        theirs.append((j["wall_s"], j["evaluations"]))
    mo, ml = statistics.median(w for w, _ in ours), statistics.median(w for w, _ in theirs)
    eo, el = ours[0][1], theirs[0][1]
    print("### aqs-shear vs LAMMPS, N = 2000, phi = 0.58, steady state, d_gamma = 5e-5, |F|_2 <= 1e-10, %d steps"
          % STEPS)
    print()
    print("| code | wall s (median of %d) | ms per step | force evaluations per step | us per evaluation |" % REPEATS)
    print("|---|---:|---:|---:|---:|")
    for name, m, e in (("aqs-shear (CG)", mo, eo), ("LAMMPS 29Sep2021 (CG, forcezero)", ml, el)):
        print("| %s | %.2f | %.2f | %.1f | %.1f |" % (name, m, 1e3 * m / STEPS, e / (STEPS + 1), 1e6 * m / e))
    print()
    print("Speed-up per unit strain (LAMMPS wall / ours, same runs): **%.2f x**; all walls: ours %s, LAMMPS %s."
          % (ml / mo, [round(w, 2) for w, _ in ours], [round(w, 2) for w, _ in theirs]))
    print()


def cost_against_n():
    print("### Cost against N (phi = 0.58, random start sheared by 0.05; d_gamma = 5e-5, 100 steps)")
    print()
    print("| N | one force evaluation, us | us per particle | AQS: evaluations per step | AQS: us per evaluation |")
    print("|---:|---:|---:|---:|---:|")
    for n in NS:
        path = random_start(n, 0.58, os.path.join(INPUTS, "random-n%d-phi0.58.h5" % n))
        fe = json.loads(run([os.path.join(BIN, "bench-force-eval"), path, str(max(20, 4000000 // n))]).stdout)
        s = aqs(["--dgamma", "5e-5", "--strain", "0.005", path], os.path.join(WORK, "n.h5"))
        e = s["work"]["evaluations"]
        print("| %d | %.1f | %.4f | %.1f | %.1f |" % (n, fe["force_eval_us"], fe["force_eval_us"] / n, e / 101,
                                                   1e6 * s["wall_s"] / e))
    print()


def window_means(path):
    import h5py
    with h5py.File(path, "r") as f:
        o = f["series"] if "series" in f else f["observables"]   # /series since 0.2
        return (float(np.mean(o["shear_stress_before/value"][1:])), float(np.mean(o["contact_number_geometric/value"][1:])))


def knobs(start):
    strain = "0.01" if QUICK else "0.05"
    print("### Accuracy knobs against run time (N = 2000 steady state at phi = 0.58, strain window %s)" % strain)
    print()
    print("Error: change of the window means of stress-before and Z_geometric relative to the tightest setting")
    print("(trajectories decorrelate after plastic events, so part of it is sampling noise of one window).")
    print()
    print("| knob | value | wall s | evaluations | mean stress | rel. error | mean Z | error in Z |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    rows = []
    for ftol in ("1e-12", "1e-10", "1e-8", "1e-6"):
        out = os.path.join(WORK, "k.h5")
        s = aqs(["--dgamma", "5e-5", "--strain", strain, "--ftol", ftol, start], out)
        rows.append(("--ftol", ftol, s, window_means(out)))
    ref = rows[0][3]
    for dg in ("2.5e-5", "1e-4", "2e-4"):
        out = os.path.join(WORK, "k.h5")
        s = aqs(["--dgamma", dg, "--strain", strain, "--ftol", "1e-10", start], out)
        rows.append(("--dgamma", dg, s, window_means(out)))
    for knob, v, s, (st, z) in rows:
        print("| %s | %s | %.2f | %d | %.4e | %.2e | %.4f | %+.4f |" % (knob, v, s["wall_s"], s["work"]["evaluations"], st,
                                                                   abs(st - ref[0]) / abs(ref[0]), z, z - ref[1]))
    print()


if __name__ == "__main__":
    os.makedirs(WORK, exist_ok=True)
    cpu = run(["sh", "-c", "lscpu | grep 'Model name' | sed 's/.*: *//'"]).stdout.strip()
    print("<!-- bench/bench-aqs.py, %s, %s, %d cores -->" % (run(["date", "-u", "+%F"]).stdout.strip(), cpu, os.cpu_count()))
    start = main_start()
    if os.path.exists("/usr/bin/lmp"):
        side_by_side(start)
    else:
        print("LAMMPS not installed: side-by-side comparison skipped (scripts/install-deps.sh --oracles)\n")
    cost_against_n()
    knobs(start)
