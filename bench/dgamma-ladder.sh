#!/bin/bash
# One more rung of the SI's d_gamma ladder ("starting from the steady state configurations with
# d_gamma = 5e-5, and progressively decreasing d_gamma"): the final frames of the reference
# study's states at FROM (default the 1e-5 continuation) sheared on at TO for STRAIN, snapshots
# every 0.01 from 0.05, then Z(r < sigma + 1e-5) over seeds (issue 16's Z offset, docs/fidelity.md).
# Usage: bench/dgamma-ladder.sh RESULTS OUTDIR [PHI=0.58] [FROM=1e-5] [TO=2.5e-6] [STRAIN=0.1] [FTOL=1e-11]
# Writes OUTDIR/seed~S.h5 and OUTDIR/fabric.json; prints the summary line of fabric.
set -euo pipefail
res=$1 out=$2 phi=${3:-0.58} from=${4:-1e-5} to=${5:-2.5e-6} strain=${6:-0.1} ftol=${7:-1e-11}
bin=$(cd "$(dirname "$0")/../bin" && pwd)
mkdir -p "$out"
for s in "$res"/shear/n~2000/phi~"$phi"/dgamma~"$from"/mu~0/damping~0/seed~*.h5; do
  name=$(basename "$s")
  [[ -s "$out/$name" ]] && continue
  "$bin"/sj-convert --frame -1 --format h5md "$s" 2>/dev/null |
    "$bin"/aqs-shear --dgamma "$to" --strain "$strain" --ftol "$ftol" --snapshot-every 0.01 --snapshot-from 0.05 \
      --checkpoint-every 0 - -o "$out/$name" 2> "$out/${name%.h5}.log"
done
"$bin"/fabric --tol 1e-5 --rattlers table1 --frames all --format json "$out"/seed~*.h5 -o "$out/fabric.json"
/usr/bin/python3 -c "
import json,sys; d=json.load(open('$out/fabric.json'))['mean']
print('phi $phi d_gamma $to:', ', '.join('%s %.4f +- %.4f' % (k, d[k]['mean'], d[k]['stderr']) for k in ('Z','rattler_fraction','Z_non_rattler','Q6')))"
