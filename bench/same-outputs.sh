#!/usr/bin/env bash
# A refactor keeps the bits: run every tool on fixed inputs with one set of binaries, and
# compare two such runs dataset by dataset (HDF5) and row by row (CSV).
#   bench/same-outputs.sh run BIN_DIR OUT_DIR      # e.g. bin/ before the change, into /tmp/before
#   bench/same-outputs.sh compare DIR_A DIR_B      # exit 1 and the files that differ
# The provenance (it names the build) and force-balance's lp_seconds column are not compared.
set -euo pipefail
case "${1:-}" in
run)
  bin=$(cd "$2" && pwd) out=$3
  mkdir -p "$out" && cd "$out"
  export PATH=$bin:$PATH
  gen-hs -n 200 --phi 0.45 --seed 3 --equil-sweeps 50 --sweeps 20 -o mc.h5md 2>/dev/null
  gen-hs -n 200 --phi 0.55 --seed 3 --equil-sweeps 50 --sweeps 0 -o md.h5md 2>/dev/null
  ls-compress --rate 0.05 --seed 2 mc.h5md -o ls.h5md 2>/dev/null
  aqs-shear --strain 0.02 --dgamma 1e-3 --snapshot-every 0.01 --contacts 1e-5 md.h5md -o aqs.h5md 2>/dev/null
  aqs-shear --strain 0.01 --dgamma 1e-3 --min fire md.h5md -o fire.h5md 2>/dev/null
  dem-friction --mu 1 --zeta-n 3 --time 2 --record-every 0.1 aqs.h5md -o dem.h5md 2>/dev/null
  dem-friction --mu 0 --time 2 --record-every 0.1 aqs.h5md -o dem0.h5md 2>/dev/null
  dem-compress --mu 1 --zeta-n 3 --eta 0.3 mc.h5md -o dc.h5md 2>/dev/null
  fabric --tol 1e-5 --frames all aqs.h5md -o fabric.csv 2>/dev/null
  gofr --log-bins mc.h5md -o gofr.csv 2>/dev/null
  percolate --tol 1e-5 aqs.h5md -o perc.csv 2>/dev/null
  freevol --max-error 1 ls.h5md -o fv.csv 2>/dev/null
  force-balance --mu 1 --tol 1e-5 aqs.h5md -o fb.h5md 2>/dev/null
  force-balance --find-mu --tol 1e-5 ls.h5md -o fbm.csv 2>/dev/null || true
  sj-convert aqs.h5md -o aqs.xyz 2>/dev/null
  ;;
compare)
  exec /usr/bin/python3 - "$2" "$3" <<'PY'
import os, sys, h5py, numpy as np
a, b = sys.argv[1:3]
def datasets(path):
    got = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda k, o: got.__setitem__(k, np.asarray(o[()])) if isinstance(o, h5py.Dataset) and k != "parameters/provenance" else None)
    return got
def rows(path):
    out = [l.rstrip("\n").split(",") for l in open(path) if not l.startswith("#")]
    for col in ("lp_seconds", "wall_s"):                # force-balance's timing columns
        if out and col in out[0]:
            k = out[0].index(col)
            out = [r[:k] + r[k + 1:] for r in out]
    return out
bad = []
for name in sorted(os.listdir(a)):
    pa, pb = os.path.join(a, name), os.path.join(b, name)
    if not os.path.exists(pb):
        bad.append(name + " (missing)"); continue
    if name.endswith(".h5md"):
        x, y = datasets(pa), datasets(pb)
        same = x.keys() == y.keys() and all(x[k].tobytes() == y[k].tobytes() for k in x)
    else:
        same = rows(pa) == rows(pb)
    if not same: bad.append(name)
print("compared %d files: %s" % (len(os.listdir(a)), "differ: " + " ".join(bad) if bad else "the same"))
sys.exit(1 if bad else 0)
PY
  ;;
*) echo "usage: bench/same-outputs.sh run BIN_DIR OUT_DIR | compare DIR_A DIR_B" >&2; exit 2 ;;
esac
