#!/usr/bin/python3
"""Run the same athermal quasistatic shear in LAMMPS, the paper's own code: an independent
oracle for aqs-shear (tests and bench/). Debian's LAMMPS (29 Sep 2021) has no
harmonic/cut pair style, so the harmonic law v(r) = (1/2)(1 - r)^2 goes in through
`pair_style table spline` (exact for a quadratic up to the spline's round-off); the
minimiser is CG with `min_modify line forcezero` (the energy-based line searches stop
near zero energy) and ftol is LAMMPS's 2-norm of the global force vector, as in
aqs-shear. Box flips: `box tilt large` plus an explicit flip without remap when the tilt
passes lx/2 (what fix deform does).

usage: lammps_aqs.py START.h5md --dgamma DG --steps K --ftol F --out CSV [--lmp /usr/bin/lmp]
                     [--line forcezero|quadratic] [--z-every K --z-out CSV [--z-tol 1e-5]]
Writes one row per step (step 0 is the initial minimisation): strain, energy per particle
and shear stress before and after minimisation (stress in aqs-shear's sign convention,
sigma_xz = -pxz), iterations and force evaluations; prints a JSON summary with wall time.
--line chooses LAMMPS's line search (forcezero, the default here, or LAMMPS's own default
quadratic). --z-every K dumps the minimised state every K steps and writes --z-out: step,
strain and Z, the mean number of neighbours closer than sigma + --z-tol (unit diameters,
minimum image in the tilted box): the paper's contact number, from LAMMPS's own states.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np


def write_start(h5path, data_path):
    with h5py.File(h5path, "r") as f:
        edges = f["particles/trajectory/box/edges/value"][-1]
        pos = f["particles/trajectory/position/value"][-1]
        diam = f["particles/trajectory/diameter"][:]
    if not np.allclose(diam, 1.0):
        sys.exit("lammps_aqs.py: only unit diameters are supported")
    h = edges.T  # columns are box vectors
    lx, ly, lz = h[0, 0], h[1, 1], h[2, 2]
    xy, xz, yz = h[0, 1], h[0, 2], h[1, 2]
    s = np.linalg.solve(h, pos.T).T
    s -= np.floor(s)
    wrapped = (h @ s.T).T
    with open(data_path, "w") as out:
        out.write("aqs-shear start configuration\n\n%d atoms\n1 atom types\n\n" % len(pos))
        out.write("0 %.17g xlo xhi\n0 %.17g ylo yhi\n0 %.17g zlo zhi\n" % (lx, ly, lz))
        out.write("%.17g %.17g %.17g xy xz yz\n\nAtoms # atomic\n\n" % (xy, xz, yz))
        for i, r in enumerate(wrapped):
            out.write("%d 1 %.17g %.17g %.17g\n" % (i + 1, r[0], r[1], r[2]))
    return len(pos)


def write_table(path, points=4000, rlo=0.5):
    r = np.linspace(rlo, 1.0, points)
    with open(path, "w") as out:
        out.write("HARM\nN %d R %.17g %.17g FPRIME -1 -1\n\n" % (points, rlo, 1.0))
        for k, rk in enumerate(r):
            out.write("%d %.17g %.17g %.17g\n" % (k + 1, rk, 0.5 * (1 - rk) ** 2, 1 - rk))


def contact_number(path, tol):
    """Z of a LAMMPS custom dump (id x y z, triclinic box): neighbours closer than 1 + tol."""
    lines = open(path).read().splitlines()
    i = lines.index(next(l for l in lines if l.startswith("ITEM: BOX BOUNDS")))
    (xlb, xhb, xy), (ylb, yhb, xz), (zlo, zhi, yz) = [tuple(map(float, lines[i + 1 + k].split())) for k in range(3)]
    xlo, xhi = xlb - min(0.0, xy, xz, xy + xz), xhb - max(0.0, xy, xz, xy + xz)
    ylo, yhi = ylb - min(0.0, yz), yhb - max(0.0, yz)
    h = np.array([[xhi - xlo, xy, xz], [0, yhi - ylo, yz], [0, 0, zhi - zlo]])  # columns: box vectors
    j = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS")))
    r = np.array([list(map(float, l.split()[1:4])) for l in lines[j + 1:]])
    s = np.linalg.solve(h, r.T).T
    z = 0
    for a in range(len(r) - 1):
        ds = s[a + 1:] - s[a]
        ds -= np.round(ds)
        d = ds @ h.T
        z += int((np.einsum("ij,ij->i", d, d) < (1 + tol) ** 2).sum())
    return 2.0 * z / len(r)


SCRIPT = """
units lj
atom_style atomic
atom_modify map array
boundary p p p
box tilt large
read_data start.data
mass 1 1.0
pair_style table spline 20000
pair_coeff 1 1 harm.table HARM 1.0
neighbor 0.1 bin
neigh_modify every 1 delay 0 check yes
min_style cg
min_modify line {line}
thermo_style custom step pe pxz
thermo_modify norm yes format float %.17g
thermo 0
minimize 0 {ftol} 1000000 10000000
print "AQS 0 $(pe:%.17g) $(pxz:%.17g) $(pe:%.17g) $(pxz:%.17g)"
variable i loop {steps}
label loop
  if "$(xz+{dgamma}*lz) > $(0.5*lx)" then "change_box all xz delta $(-lx) units box"
  change_box all xz delta $({dgamma}*lz) remap units box
  run 0
  variable eb equal $(pe:%.17g)
  variable sb equal $(pxz:%.17g)
  minimize 0 {ftol} 1000000 10000000
  print "AQS $i ${{eb}} ${{sb}} $(pe:%.17g) $(pxz:%.17g)"
  {dump}
next i
jump SELF loop
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("start")
    ap.add_argument("--dgamma", type=float, required=True)
    ap.add_argument("--steps", type=int, required=True)
    ap.add_argument("--ftol", type=float, default=1e-10)
    ap.add_argument("--out", required=True)
    ap.add_argument("--lmp", default="/usr/bin/lmp")
    ap.add_argument("--line", choices=["forcezero", "quadratic"], default="forcezero")
    ap.add_argument("--z-every", type=int, default=0)
    ap.add_argument("--z-out")
    ap.add_argument("--z-tol", type=float, default=1e-5)
    a = ap.parse_args()
    if a.z_every and not a.z_out:
        sys.exit("lammps_aqs.py: --z-every needs --z-out")
    dump = ('if "$(v_i %% %d) == 0" then "write_dump all custom snap.$i id x y z modify sort id format float %%.17g"'
            % a.z_every) if a.z_every else ""
    with tempfile.TemporaryDirectory() as work:
        n = write_start(a.start, os.path.join(work, "start.data"))
        write_table(os.path.join(work, "harm.table"))
        with open(os.path.join(work, "in.aqs"), "w") as f:
            f.write(SCRIPT.format(ftol=a.ftol, steps=a.steps, dgamma=repr(a.dgamma), line=a.line, dump=dump))
        t0 = time.monotonic()
        p = subprocess.run([a.lmp, "-in", "in.aqs", "-log", "log.lammps", "-screen", "none"], cwd=work,
                           capture_output=True, text=True)
        wall = time.monotonic() - t0
        log = open(os.path.join(work, "log.lammps")).read()
        zrows = [(k, k * a.dgamma, contact_number(os.path.join(work, "snap.%d" % k), a.z_tol))
                 for k in range(a.z_every, a.steps + 1, a.z_every)] if a.z_every and p.returncode == 0 else []
    if p.returncode != 0:
        sys.exit("lammps_aqs.py: lmp failed:\n" + log[-2000:] + p.stderr[-2000:])
    rows = [l.split()[1:] for l in log.splitlines() if l.startswith("AQS ")]
    evals = [tuple(map(int, m)) for m in re.findall(r"Iterations, force evaluations = (\d+) (\d+)", log)]
    loop_times = [float(t) for t in re.findall(r"Loop time of ([0-9.eE+-]+)", log)]
    if len(rows) != a.steps + 1 or len(evals) != a.steps + 1:
        sys.exit("lammps_aqs.py: expected %d AQS rows, got %d (%d minimisations)" % (a.steps + 1, len(rows), len(evals)))
    with open(a.out, "w") as out:
        out.write("step,strain,energy_before,shear_stress_before,energy,shear_stress,iterations,evaluations\n")
        for (step, eb, pb, ea, pa), (it, ev) in zip(rows, evals):
            k = int(step)
            out.write("%d,%.17g,%s,%.17g,%s,%.17g,%d,%d\n" % (k, k * a.dgamma, eb, -float(pb), ea, -float(pa), it, ev))
    if a.z_out:
        with open(a.z_out, "w") as out:
            out.write("step,strain,z\n")
            for k, g, z in zrows:
                out.write("%d,%.17g,%.6f\n" % (k, g, z))
    total_evals = sum(e for _, e in evals)
    print(json.dumps({"tool": "lammps", "n": n, "steps": a.steps, "wall_s": wall, "loop_time_s": sum(loop_times),
                      "evaluations": total_evals, "us_per_evaluation": 1e6 * wall / max(total_evals, 1)}))


if __name__ == "__main__":
    main()
