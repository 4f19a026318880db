#!/usr/bin/python3
"""N unit spheres at uniformly random (overlapping) centres in a cubic box at packing
fraction PHI, as extended XYZ: the start of a soft-sphere jamming by minimisation
(aqs-shear --strain 0) or a violent DEM start (tests, bench/bench-dem.sh).
Usage: scripts/random_centres.py N PHI SEED FILE"""
import sys

import numpy as np

if len(sys.argv) != 5:
    sys.exit(__doc__)
n, phi, seed, path = int(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
L = (n * np.pi / 6 / phi) ** (1 / 3)
x = np.random.default_rng(seed).uniform(0, L, (n, 3))
with open(path, "w") as f:
    f.write("%d\nLattice=\"%r 0 0 0 %r 0 0 0 %r\" Properties=species:S:1:pos:R:3:radius:R:1 pbc=\"T T T\"\n" % (n, L, L, L))
    for r in x:
        f.write("X %r %r %r 0.5\n" % tuple(r))
