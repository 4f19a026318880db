"""The LAMMPS gran/hooke/history oracle of dem-friction, written once (tests/dem-friction.bats and
bench/bench-dem-lammps.py use it): one start as extended XYZ for dem-friction and as a LAMMPS
data file (atom_style sphere, mass 1 per sphere), and the LAMMPS input deck of the same model.

LAMMPS's pair_style gran/hooke/history kn kt gamma_n gamma_t xmu dampflag is our
--kn --kt --zeta-n --zeta-t --mu with the normal force not clipped (--normal-force linear);
units lj, nve/sphere, neighbour lists rebuilt whenever a sphere moved half the skin.
"""
import subprocess

import numpy as np


def write_start(directory, x, L, tilt, diameter):
    """start.xyz (dem-friction) and data.lmp (LAMMPS) in `directory`: positions x [N,3] in a
    box of side L with tilt xz = `tilt` (a length), every sphere of diameter `diameter`."""
    n = len(x)
    with open("%s/start.xyz" % directory, "w") as f:
        f.write("%d\nLattice=\"%r 0 0 0 %r 0 %r 0 %r\" Properties=species:S:1:pos:R:3:radius:R:1 pbc=\"T T T\"\n"
                % (n, L, L, tilt, L))
        for r in x:
            f.write("X %r %r %r %r\n" % (*r, diameter / 2))
    with open("%s/data.lmp" % directory, "w") as f:
        f.write("oracle\n\n%d atoms\n1 atom types\n0 %r xlo xhi\n0 %r ylo yhi\n0 %r zlo zhi\n0 %r 0 xy xz yz\n\nAtoms\n\n"
                % (n, L, L, L, tilt))
        for i, r in enumerate(x):
            f.write("%d 1 %r %r %r %r %r\n" % (i + 1, diameter, 6 / (np.pi * diameter ** 3), *r))  # mass 1


def write_deck(directory, *, mu, dt, steps, zeta_n=0.0, zeta_t=0.0, skin=0.3, pxz=False, final_dump=False):
    """in.lmp in `directory`: kn = kt = 2, the damping and friction given, `steps` steps of `dt`
    from data.lmp; pxz prints the final -sigma_xz (thermo), final_dump writes the velocities and
    spins sorted by id to final.txt (17 digits)."""
    damped = 1 if zeta_n or zeta_t else 0
    deck = f"""units lj
atom_style sphere
boundary p p p
comm_modify vel yes
read_data data.lmp
pair_style gran/hooke/history 2.0 2.0 {zeta_n!r} {zeta_t!r} {mu!r} {damped}
pair_coeff * *
neighbor {skin!r} bin
neigh_modify delay 0 every 1 check yes
fix 1 all nve/sphere
timestep {dt!r}
"""
    if pxz:
        deck += f"thermo_style custom step pxz\nthermo_modify format float %.17g\nthermo {steps}\n"
    deck += f"run {steps}\n"
    if final_dump:
        deck += "write_dump all custom final.txt id vx vy vz omegax omegay omegaz modify sort id format float %.17g\n"
    with open("%s/in.lmp" % directory, "w") as f:
        f.write(deck)


def run_lammps(directory, lmp="/usr/bin/lmp", timeout=None):
    """Runs in.lmp in `directory`; returns its screen output (lines)."""
    cmd = ([] if timeout is None else ["timeout", str(timeout)]) + [lmp, "-in", "in.lmp", "-log", "none"]
    return subprocess.run(cmd, cwd=directory, check=True, capture_output=True, text=True).stdout.splitlines()


def final_minus_pxz(lines):
    """-pxz of the last thermo row (the row after the header's first data row)."""
    head = [k for k, l in enumerate(lines) if l.split()[:1] == ["Step"]][0]
    return -float(lines[head + 2].split()[1])


def random_start(directory, n=30, phi=0.5, tilt=0.3, seed=3):
    """The tests' start: n unit spheres at random (overlapping) centres at packing fraction phi
    in a cubic box of side L tilted by xz = tilt L."""
    L = (n * np.pi / 6 / phi) ** (1 / 3)
    x = np.random.default_rng(seed).uniform(0, 1, (n, 3)) @ np.array([[L, 0, tilt * L], [0, L, 0], [0, 0, L]]).T
    write_start(directory, x, L, tilt * L, 1.0)
