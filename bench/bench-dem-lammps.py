#!/usr/bin/python3
"""dem-friction side by side with LAMMPS gran/hooke/history (issue 15, the DEM row).

The same start for both: N = 2000 random centres at phi = 0.64 minimised by aqs-shear (a jammed
soft-sphere packing, Z ~ 6.35), diameters x (1 + 1e-5) and the affine strain step 5e-5 applied
here (the tilt follows), written once as extended XYZ (dem-friction --compress 0 --strain-step
0) and as a LAMMPS data file (mass 1 per sphere). Then mu = 1, kn = kt = 2, zeta_n = 3,
zeta_t = 1.5, dt = 0.01, 20,000 steps, the normal force not clipped (LAMMPS's model), the
neighbour skin 0.1 for both. REPEATS runs of each, alternating, wall time of the whole process;
medians and the ratio. DEM_BEFORE=path adds an older dem-friction binary to the same rounds
(only options it knows: --allow-attraction). One more run with --sliding lammps (LAMMPS's rule)
gives the agreement: the final -pxz of LAMMPS against our shear_stress_zx.

Usage: bench/bench-dem-lammps.py        (Markdown on stdout; REPEATS=3, STEPS=20000)
"""
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))
import lammps_gran  # noqa: E402  (the start and deck of the tests' LAMMPS oracle)

BIN = os.path.join(ROOT, "bin")
REPEATS = int(os.environ.get("REPEATS", "3"))
STEPS = int(os.environ.get("STEPS", "20000"))
BEFORE = os.environ.get("DEM_BEFORE", "")
N, PHI, SEED, DT, COMPRESS, DGAMMA = 2000, 0.64, 1, 0.01, 1e-5, 5e-5
LMP = "/usr/bin/lmp"


def run(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        sys.exit("bench-dem-lammps: %s failed:\n%s" % (" ".join(cmd), p.stderr[-3000:]))
    return p


def timed(cmd, **kw):
    """Wall and CPU (user + system of the child) seconds of one run."""
    t, r0 = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
    p = run(cmd, **kw)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (time.perf_counter() - t, r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime), p


def make_start(tmp):
    """The jammed packing, then the paper's start (compress, strain step) as XYZ and LAMMPS data."""
    run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "random_centres.py"), str(N), str(PHI), str(SEED),
         os.path.join(tmp, "random.xyz")])
    run([os.path.join(BIN, "aqs-shear"), "--strain", "0", "--ftol", "1e-12", os.path.join(tmp, "random.xyz"),
         "-o", os.path.join(tmp, "jammed.h5")])
    with h5py.File(os.path.join(tmp, "jammed.h5"), "r") as f:
        x = f["particles/trajectory/position/value"][-1]
        edges = np.asarray(f["particles/trajectory/box/edges/value"][-1])
    L = (N * np.pi / 6 / PHI) ** (1 / 3)
    assert np.allclose(np.diag(edges) if edges.ndim == 2 else edges, L) and np.count_nonzero(edges) == 3, edges
    x = x % L
    x[:, 0] += DGAMMA * x[:, 2]
    lammps_gran.write_start(tmp, x, L, DGAMMA * L, 1 + COMPRESS)
    lammps_gran.write_deck(tmp, mu=1.0, dt=DT, steps=STEPS, zeta_n=3.0, zeta_t=1.5, skin=0.1, pxz=True)


def lammps(tmp):
    wall, p = timed([LMP, "-in", "in.lmp", "-log", "none"], cwd=tmp)
    return wall, lammps_gran.final_minus_pxz(p.stdout.splitlines())


def dem(tmp, binary, extra):
    cmd = [binary, "--mu", "1", "--zeta-n", "3", "--dt", str(DT), "--time", str(STEPS * DT), "--compress", "0",
           "--strain-step", "0", "--record-every", str(STEPS * DT / 400), "--allow-attraction", *extra, "start.xyz", "-o", "dem.h5"]
    wall, p = timed(cmd, cwd=tmp)
    s = json.loads(p.stderr.strip().splitlines()[-1])
    return wall, s


def main():
    with tempfile.TemporaryDirectory() as tmp:
        make_start(tmp)
        now = os.path.join(BIN, "dem-friction")
        rows = {"LAMMPS gran/hooke/history": [], "dem-friction": []}
        if BEFORE:
            rows["dem-friction (before)"] = []
        balance = {}
        for _ in range(REPEATS):
            rows["LAMMPS gran/hooke/history"].append(lammps(tmp)[0])
            w, s = dem(tmp, now, [])
            rows["dem-friction"].append(w)
            balance["dem-friction"] = s["error"]["energy_balance"]
            if BEFORE:
                w, s = dem(tmp, BEFORE, [])
                rows["dem-friction (before)"].append(w)
                balance["dem-friction (before)"] = s["error"]["energy_balance"]
        _, minus_pxz = lammps(tmp)
        _, s = dem(tmp, now, ["--sliding", "lammps", "--series", "rows.csv"])
        d = np.genfromtxt(os.path.join(tmp, "rows.csv"), delimiter=",", names=True, skip_header=1)
        cpu = os.cpu_count()
        model = open("/proc/cpuinfo").read().split("model name")[1].split("\n")[0].strip(": \t")
        print("# dem-friction against LAMMPS, %s, %d cores, %s" % (time.strftime("%F %H:%M UTC", time.gmtime()), cpu, model))
        print()
        print("N = %d, phi = %.2f jammed (Z = %.3f), mu = 1, zeta_n = 3, zeta_t = 1.5, dt = %g, %d steps, linear normal "
              "force, skin 0.1; wall and CPU of the whole process, %d runs each, alternating" % (N, PHI, d["contact_number"][0], DT,
                                                                                       STEPS, REPEATS))
        print()
        print("| program | wall runs (s) | median wall s | median CPU s | steps/s (CPU) | energy balance | LAMMPS / this (wall) | (CPU) |")
        print("|---|---|---:|---:|---:|---:|---:|---:|")
        lam = rows["LAMMPS gran/hooke/history"]
        ref_wall, ref_cpu = statistics.median([w for w, _ in lam]), statistics.median([c for _, c in lam])
        for name, ws in rows.items():
            mw, mc = statistics.median([w for w, _ in ws]), statistics.median([c for _, c in ws])
            b = "%.2e" % balance[name] if name in balance else "-"
            print("| %s | %s | %.2f | %.2f | %.0f | %s | %.2f | %.2f |" % (name, " ".join("%.2f" % w for w, _ in ws), mw, mc,
                                                                         STEPS / mc, b, ref_wall / mw, ref_cpu / mc))
        print()
        zx, xz = d["shear_stress_zx"][-1], d["shear_stress"][-1]
        print("Agreement at t = %g (--sliding lammps): -pxz LAMMPS %.6e, shear_stress_zx %.6e (rel. diff %.1e; S_xz %.6e); "
              "Z %.4f -> %.4f" % (STEPS * DT, minus_pxz, zx, abs(zx - minus_pxz) / abs(minus_pxz), xz,
                                 d["contact_number"][0], d["contact_number"][-1]))


if __name__ == "__main__":
    main()
