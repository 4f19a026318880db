#!/usr/bin/env bash
# Issue 28, cheap experiment 1: the D + 1 = 4 percolation threshold (SI Fig. 6; the paper: 0.53)
# under percolate's two readings, stable4 (Z >= 4, contacts not in one half space) and
# stable4-nr (the same counting only contacts between spheres of Z >= 4). States made as the
# study makes them (gen-hs MC at phi, aqs-shear at 5e-5 to strain 2, 11 snapshots from 1.0),
# in a temporary directory; one TSV row per (N, phi, rule) on stdout: probability over the
# configurations (seeds x 11 snapshots) with its binomial error, the spread of the per-seed
# probabilities (the seed as the unit: standard error of the per-seed fractions), and the mean
# selected fraction.
# Usage: bench/percolation-d4.sh [NS] [PHIS] [SEEDS]
#   e.g. bench/percolation-d4.sh "500 1000" "0.47 0.50 0.52 0.53 0.54 0.55" "1 2 3 4 5"
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
NS=${1:-500} PHIS=${2:-"0.47 0.50 0.52 0.53 0.54 0.55"} SEEDS=${3:-"1 2 3 4 5"}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
printf 'n\tphi\trule\tconfigurations\tprobability\tprobability_err\tseed_err\tselected_fraction\tstate_s\n'
for n in $NS; do
  for phi in $PHIS; do
    t0=$(date +%s)
    for seed in $SEEDS; do
      gen-hs -n "$n" --phi "$phi" --seed "$seed" --equil-sweeps 1000 --sweeps 4000 -o "$dir/f.h5md" 2>/dev/null
      aqs-shear --dgamma 5e-5 --strain 2.0 --ftol 1e-10 --snapshot-every 0.1 --snapshot-from 1.0 "$dir/f.h5md" \
        -o "$dir/s$seed.h5md" 2>/dev/null
    done
    state_s=$(( ($(date +%s) - t0) ))
    for rule in stable4 stable4-nr; do
      percolate --tol 1e-5 --rule "$rule" --frames all --format json "$dir"/s*.h5md -o "$dir/p.json" 2>/dev/null
      /usr/bin/python3 - "$dir/p.json" "$n" "$phi" "$rule" "$state_s" <<'PY'
import json, math, re, sys
from collections import defaultdict
doc = json.load(open(sys.argv[1]))
configs = doc["per_configuration"]
per_seed = defaultdict(list)
for c in configs:
    per_seed[re.search(r"s(\d+)\.h5md", c["file"]).group(1)].append(1.0 if c["percolates"] else 0.0)
p = sum(1.0 if c["percolates"] else 0.0 for c in configs) / len(configs)
means = [sum(v) / len(v) for v in per_seed.values()]
k = len(means)
mean = sum(means) / k
seed_err = math.sqrt(sum((m - mean) ** 2 for m in means) / (k - 1) / k) if k > 1 else float("nan")
sel = sum(c["selected"] / c["n"] for c in configs) / len(configs)
print("\t".join([sys.argv[2], sys.argv[3], sys.argv[4], str(len(configs)), "%.4g" % p,
                 "%.3g" % math.sqrt(p * (1 - p) / len(configs)), "%.3g" % seed_err, "%.4g" % sel, sys.argv[5]]))
PY
    done
  done
done
