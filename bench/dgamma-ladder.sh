#!/bin/bash
# One more rung of the SI's d_gamma ladder ("starting from the steady state configurations with
# d_gamma = 5e-5, and progressively decreasing d_gamma"): the final frames of the reference
# study's states at FROM (default the 1e-5 continuation) sheared on at TO for STRAIN, snapshots
# every 0.01 from 0.05, then Z(r < sigma + 1e-5) over seeds (issue 16's Z offset, docs/fidelity.md).
# Usage: bench/dgamma-ladder.sh RESULTS [PHI=0.58] [FROM=1e-5] [TO=2.5e-6] [STRAIN=0.1] [FTOL=1e-11]
# Reads RESULTS/shear/n~2000/phi~PHI/dgamma~FROM/mu~0/damping~0/seed~S.h5md (every seed there);
# writes RESULTS/ladder/n~2000/phi~PHI/from~FROM/dgamma~TO/seed~S.h5md (+ .log) and fabric.json
# there, and prints fabric's means. bench/z_offset.py reads that directory into z_offset.csv.
# A seed whose output exists is not rerun; each output is written under a temporary name first.
set -euo pipefail
res=$1 phi=${2:-0.58} from=${3:-1e-5} to=${4:-2.5e-6} strain=${5:-0.1} ftol=${6:-1e-11}
bin=$(cd "$(dirname "$0")/../bin" && pwd)
out="$res/ladder/n~2000/phi~$phi/from~$from/dgamma~$to"
mkdir -p "$out"
shopt -s nullglob
states=("$res"/shear/n~2000/phi~"$phi"/dgamma~"$from"/mu~0/damping~0/seed~*.h5md)
[[ ${#states[@]} -gt 0 ]] || { echo "dgamma-ladder: no states at $res/shear/n~2000/phi~$phi/dgamma~$from" >&2; exit 1; }
for s in "${states[@]}"; do
  name=$(basename "$s")
  [[ -s "$out/$name" ]] && continue
  "$bin"/sj-convert --frame -1 --format h5md "$s" 2>/dev/null |
    "$bin"/aqs-shear --dgamma "$to" --strain "$strain" --ftol "$ftol" --snapshot-every 0.01 --snapshot-from 0.05 \
      --checkpoint-every 0 - -o "$out/$name" 2> "$out/${name%.h5md}.log"
done
"$bin"/fabric --tol 1e-5 --rattlers table1 --frames all --format json "$out"/seed~*.h5md -o "$out/fabric.json"
/usr/bin/python3 -c "
import json,sys; d=json.load(open('$out/fabric.json'))['mean']
print('phi $phi d_gamma $to:', ', '.join('%s %.4f +- %.4f' % (k, d[k]['mean'], d[k]['stderr']) for k in ('Z','rattler_fraction','Z_non_rattler','Q6')))"
