#!/usr/bin/env bash
# Issue 28: "our AQS is right", shown on the paper's stated protocol. From one start (a phi = 0.58
# hard-sphere state, N = 500, gen-hs as the reference config makes it), the AQS at d_gamma = 5e-5
# to strain 1, ftol 1e-10 (2-norm of the force vector in both codes), and Z(r < sigma + 1e-5) over
# the second half (snapshots every 0.02 from 0.5: 26), by
#   aqs-shear (this project), then fabric --tol 1e-5;
#   LAMMPS (scripts/lammps_aqs.py: CG, the same harmonic law) with min_modify line forcezero;
#   LAMMPS with its default line search (quadratic).
# Usage: bench/lammps_same_start.sh START.h5md > validation/n2000/lammps_same_start.csv
set -euo pipefail
start=$(realpath "$1")
cd "$(dirname "$0")/.."
repo=$PWD
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir"
echo "code,line_search,snapshots,z,z_err,evaluations,wall_s"
t0=$(date +%s.%N)
"$repo"/bin/aqs-shear --dgamma 5e-5 --strain 1 --ftol 1e-10 --snapshot-every 0.02 --snapshot-from 0.5 "$start" -o aqs.h5md 2> aqs.err
t1=$(date +%s.%N)
"$repo"/bin/fabric --tol 1e-5 --frames all --format json aqs.h5md -o fabric.json 2> /dev/null
/usr/bin/python3 - "$t0" "$t1" <<'PY'
import json, sys
d = json.load(open("fabric.json"))
w = json.loads(open("aqs.err").read().strip().splitlines()[-1])["work"]
print("aqs-shear,cg (its own),%d,%.4f,%.4f,%s,%.1f" % (d["samples"], d["mean"]["Z"]["mean"], d["mean"]["Z"]["stderr"],
      w.get("evaluations", ""), float(sys.argv[2]) - float(sys.argv[1])))
PY
for line in forcezero quadratic; do
  /usr/bin/python3 "$repo"/scripts/lammps_aqs.py "$start" --dgamma 5e-5 --steps 20000 --ftol 1e-10 --line $line \
    --out lmp.csv --z-every 400 --z-out z.csv > sum.json
  /usr/bin/python3 - "$line" <<'PY'
import csv, json, math, sys
z = [float(r["z"]) for r in csv.DictReader(open("z.csv")) if float(r["strain"]) >= 0.5 - 1e-9]
m = sum(z) / len(z)
se = math.sqrt(sum((x - m) ** 2 for x in z) / (len(z) - 1) / len(z))
s = json.load(open("sum.json"))
print("lammps,%s,%d,%.4f,%.4f,%d,%.1f" % (sys.argv[1], len(z), m, se, s["evaluations"], s["wall_s"]))
PY
done
