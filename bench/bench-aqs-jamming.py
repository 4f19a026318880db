#!/usr/bin/python3
"""aqs-shear near jamming (issue 15, item 2): force evaluations and wall time per AQS step
against phi and against d_gamma, printed as Markdown tables for bench/RESULTS.md.

Starts (N = 2000, made once under benchmarks/inputs/):
- phi = 0.64: the issue's row. A jammed LS packing (gen-hs fluid at 0.45, ls-compress
  --rate 0.01 --unit-diameter to P = 1e12, phi_J ~ 0.636) with box and positions rescaled
  to phi = 0.64, then energy-minimised by aqs-shear --strain 0 (so that step 0 of every
  run below costs one evaluation and the figures are per strain step).
- phi < 0.64: random centres at phi, sheared by 0.05 with aqs-shear (as bench-aqs.py's
  cost-against-N starts): the contact states of a sheared, unjammed or shear-jammed system.
Runs: STEPS steps of d_gamma with |F|_2 <= FTOL, `--min METHODS` (space-separated), and
LAMMPS (scripts/lammps_aqs.py) on the phi = 0.64 row when /usr/bin/lmp exists.

The last column compares each method's states with the first method's (the reference, cg):
the largest |stress after - reference| over the steps, relative to the largest |reference|
("same state" when it is ~1e-8 or below; a different minimum after some step shows as
~1e-2 ... 1; unjammed runs with zero reference stress: the absolute difference).

Environment: STEPS (20), FTOL (1e-12), METHODS ("cg pcg"), PHIS ("0.45 0.50 0.54 0.58 0.61 0.64"),
DGAMMAS ("5e-5 5e-7 5e-9 5e-12"), LAMMPS (1: run it), QUICK=1 (N = 500, 5 steps).
"""
import csv
import json
import os
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "bin")
WORK = os.path.join(ROOT, "benchmarks", "aqs-jamming")
INPUTS = os.path.join(ROOT, "benchmarks", "inputs")
QUICK = os.environ.get("QUICK") == "1"
N = 500 if QUICK else 2000
STEPS = int(os.environ.get("STEPS", "5" if QUICK else "20"))
FTOL = os.environ.get("FTOL", "1e-12")
METHODS = os.environ.get("METHODS", "cg pcg").split()
PHIS = [float(p) for p in os.environ.get("PHIS", "0.45 0.50 0.54 0.58 0.61 0.64").split()]
DGAMMAS = os.environ.get("DGAMMAS", "5e-5 5e-7 5e-9 5e-12").split()
LAMMPS = os.environ.get("LAMMPS", "1") == "1" and os.path.exists("/usr/bin/lmp")


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("bench-aqs-jamming: %s failed:\n%s" % (" ".join(cmd), p.stderr[-3000:]))
    return p


def aqs(args, out, series=None):
    extra = ["--series", series] if series else []
    p = run([os.path.join(BIN, "aqs-shear"), "--reproducible", *args, *extra, "-o", out])
    return json.loads(p.stderr.strip().splitlines()[-1])


def rescale(src, phi, out):
    """Copy of src with box and positions scaled to packing fraction phi."""
    with h5py.File(src, "r") as f:
        data = f.id.get_file_image()
    with open(out, "wb") as g:
        g.write(data)
    with h5py.File(out, "r+") as f:
        p = f["particles/trajectory"]
        edges, d = p["box/edges/value"][-1], p["diameter"][:]
        phi0 = np.pi / 6 * np.sum(d ** 3) / abs(np.linalg.det(edges))
        s = (phi0 / phi) ** (1 / 3)
        p["box/edges/value"][...] *= s
        p["position/value"][...] *= s
    return phi0


def jammed_start():
    path = os.path.join(INPUTS, "jammed-n%d-phi0.64.h5" % N)
    if os.path.exists(path):
        return path
    fluid, ls, scaled = (os.path.join(INPUTS, "%s-n%d.h5" % (k, N)) for k in ("fluid045", "ls", "ls-phi0.64"))
    run([os.path.join(BIN, "gen-hs"), "-n", str(N), "--phi", "0.45", "--seed", "1", "--equil-sweeps", "200",
         "--sweeps", "10", "-o", fluid])
    run([os.path.join(BIN, "ls-compress"), "--rate", "0.01", "--unit-diameter", fluid, "-o", ls])
    rescale(ls, 0.64, scaled)
    aqs(["--strain", "0", "--ftol", FTOL, scaled], path)
    return path


def sheared_start(phi):
    path = os.path.join(INPUTS, "random-n%d-phi%.2f-sheared.h5" % (N, phi))
    if os.path.exists(path):
        return path
    # The random centres of scripts/random_centres.py (seed N: the same start as before).
    xyz = path + ".xyz"
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "random_centres.py"), str(N), repr(phi), str(N), xyz],
                   check=True)
    aqs(["--strain", "0.05", "--ftol", FTOL, xyz], path)
    os.remove(xyz)
    return path


def per_step(method, start, dgamma):
    """(evaluations per step, ms per step, Z, summary, shear stress after each step) over steps
    1..STEPS (step 0: the start's own minimum)."""
    out, series = os.path.join(WORK, "o.h5"), os.path.join(WORK, "s.csv")
    s = aqs(["--min", method, "--dgamma", dgamma, "--strain", repr(STEPS * float(dgamma)), "--ftol", FTOL, start],
            out, series)
    with open(series) as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    steps = [r for r in rows if int(r["step"]) >= 1]
    evals = sum(float(r["evaluations"]) for r in steps) / len(steps)
    z = float(steps[-1]["contact_number"])
    stress = np.array([float(r["shear_stress"]) for r in steps])
    return evals, 1e3 * s["wall_s"] / STEPS, z, s, stress


def deviation(stress, reference):
    """Largest difference of the shear stress after minimisation over the steps, relative to
    the largest |reference| of the run (unjammed runs, whose reference is zero: absolute)."""
    scale = np.max(np.abs(reference))
    d = float(np.max(np.abs(stress - reference)))
    return "%.1e" % (d / scale) if scale > 0 else "%.1e abs" % d


def lammps(start, dgamma):
    p = run([os.path.join(ROOT, "scripts", "lammps_aqs.py"), start, "--dgamma", dgamma, "--steps", str(STEPS),
             "--ftol", FTOL, "--out", os.path.join(WORK, "lammps.csv")])
    j = json.loads(p.stdout.strip().splitlines()[-1])
    return j["evaluations"] / (STEPS + 1), 1e3 * j["wall_s"] / STEPS


def main():
    os.makedirs(WORK, exist_ok=True)
    os.makedirs(INPUTS, exist_ok=True)
    cpu = run(["sh", "-c", "lscpu | grep 'Model name' | sed 's/.*: *//'"]).stdout.strip()
    print("<!-- bench/bench-aqs-jamming.py, %s, %s, %d cores -->" % (run(["date", "-u", "+%F"]).stdout.strip(), cpu,
                                                                    os.cpu_count()))
    jam = jammed_start()
    starts = {phi: (jam if abs(phi - 0.64) < 1e-9 else sheared_start(phi)) for phi in PHIS}
    print("### Evaluations and wall per AQS step against phi (N = %d, %d steps of 5e-5, |F|_2 <= %s)" % (N, STEPS, FTOL))
    print()
    print("| phi | start | method | Z after | evaluations per step | ms per step | stress vs %s |" % METHODS[0])
    print("|---:|---|---|---:|---:|---:|---:|")
    for phi in PHIS:
        kind = "LS jammed, rescaled" if starts[phi] == jam else "random, sheared 0.05"
        ref = None
        for m in METHODS:
            e, ms, z, _, stress = per_step(m, starts[phi], "5e-5")
            ref = stress if ref is None else ref
            print("| %.2f | %s | %s | %.3f | %.0f | %.1f | %s |" % (phi, kind, m, z, e, ms, deviation(stress, ref)))
        if LAMMPS and starts[phi] == jam:
            e, ms = lammps(jam, "5e-5")
            print("| %.2f | %s | LAMMPS (CG, forcezero) | - | %.0f | %.1f |" % (phi, kind, e, ms))
    print()
    print("### Evaluations and wall per AQS step against d_gamma (N = %d, phi = 0.64 jammed, %d steps, |F|_2 <= %s)"
          % (N, STEPS, FTOL))
    print()
    print("| d_gamma | method | evaluations per step | ms per step | stress vs %s |" % METHODS[0])
    print("|---:|---|---:|---:|---:|")
    for dg in DGAMMAS:
        ref = None
        for m in METHODS:
            e, ms, _, _, stress = per_step(m, jam, dg)
            ref = stress if ref is None else ref
            print("| %s | %s | %.0f | %.1f | %s |" % (dg, m, e, ms, deviation(stress, ref)))
    print()


if __name__ == "__main__":
    main()
