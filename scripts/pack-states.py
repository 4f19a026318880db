#!/usr/bin/python3
"""Keep the committed N = 2000 states (validation/n2000/states) within the issue's 60 MB.

Usage: [FULL_SEEDS=K] scripts/pack-states.py [DIR]

1. Every file is rewritten by the current writer (sj-convert, which appends its record to the
   provenance): large float64 arrays are then stored byte-shuffled and deflated (lib/h5md.cpp),
   ~11 % smaller, and every dataset is checked equal bit for bit to the old file's before the
   old one is replaced. A file already compressed is left as it is (the script can be rerun).
2. Seeds above K (FULL_SEEDS, default 5: config/reference.yaml's seeds, whose snapshots Table
   I averages) are Fig. 4's extra configurations: the DEM starts from the 1e-5 file's last
   frame, bench/fig3c_n2000.py from the 5e-5 file's. Their two files keep that last frame alone
   (sj-convert --frame -1: the frame, its contacts, the thinned series and the provenance, under
   the same names), checked equal to the full file's last frame: 0.26 MB a state instead of 1.0.
   rules/common.smk's restored_state takes an archived file only when it holds every snapshot
   of the config's recipe, so a config that asks for those seeds' snapshots runs the AQS.
"""
import json
import os
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SJ = os.path.join(ROOT, "bin", "sj-convert")
DIR = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "validation", "n2000", "states")
FULL = int(os.environ.get("FULL_SEEDS", "5"))


def compressed(path):
    with h5py.File(path, "r") as f:
        return f["particles/trajectory/position/value"].compression is not None


def bits(x):
    x = np.asarray(x)
    return x.view("u%d" % x.dtype.itemsize) if x.dtype.kind == "f" else x


def same(a_path, b_path, frame=None):
    """Every dataset of b equals a's (a's last frame for frame-dependent ones if frame == -1),
    the provenance apart (b has one more record)."""
    bad = []
    with h5py.File(a_path, "r") as a, h5py.File(b_path, "r") as b:
        def visit(name, o):
            if not isinstance(o, h5py.Dataset) or name == "parameters/provenance":
                return
            y = o[()]
            x = a[name][()]
            if frame is not None and np.ndim(x) > 0 and np.ndim(x) == np.ndim(y) and len(x) != len(y):
                x = x[frame:]  # a per-frame element: the last frame's entry
            if np.shape(x) != np.shape(y) or not np.array_equal(bits(x), bits(y)):
                bad.append(name)
        b.visititems(visit)
        pa, pb = (json.loads(f["parameters/provenance"][()]) for f in (a, b))
        if pb[:-1] != pa or pb[-1]["tool"] != "sj-convert":
            bad.append("parameters/provenance")
    return bad


def convert(src, dst, extra=()):
    tmp = dst + ".tmp"
    r = subprocess.run([SJ, *extra, src, "-o", tmp], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("pack-states: %s: sj-convert failed: %s" % (src, r.stderr.strip().splitlines()[-1:]))
    return tmp


before = after = 0
for d in sorted(os.listdir(DIR)):
    if not d.startswith("phi~"):
        continue
    for s in sorted(os.listdir(os.path.join(DIR, d)), key=lambda x: int(x.split("~")[1])):
        here = os.path.join(DIR, d, s)
        seed = int(s.split("~")[1])
        for name in sorted(os.listdir(here)):
            path = os.path.join(here, name)
            if not name.endswith(".h5md"):
                continue
            before += os.path.getsize(path)
            with h5py.File(path, "r") as f:
                frames = len(f["particles/trajectory/position/value"])
            if seed > FULL and name.startswith("dgamma~") and frames > 1:
                tmp = convert(path, path, ["--frame", "-1"])
                bad = same(path, tmp, frame=-1)
                if bad:
                    os.remove(tmp)
                    sys.exit("pack-states: %s: the last frame differs in %s" % (path, bad))
                os.replace(tmp, path)
                after += os.path.getsize(path)
                print("pack-states: %s: its last frame of %d" % (path, frames), file=sys.stderr)
                continue
            if compressed(path):
                after += os.path.getsize(path)
                continue
            tmp = convert(path, path)
            bad = same(path, tmp)
            if bad:
                os.remove(tmp)
                sys.exit("pack-states: %s: the rewritten file differs in %s" % (path, bad))
            os.replace(tmp, path)
            after += os.path.getsize(path)
print("pack-states: %.1f MB -> %.1f MB" % (before / 1e6, after / 1e6), file=sys.stderr)
