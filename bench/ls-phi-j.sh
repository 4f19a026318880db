#!/bin/bash
# phi_J of the LS route at N = 2000 (ls-compress --rescale cycle, as in Skoge et al.'s code), from the
# reference study's five phi = 0.45 fluids, in both rate units, against Skoge et al.'s 0.601 (g = 0.1) and
# 0.6376 (g = 0.01). Usage: bench/ls-phi-j.sh [FLUID_DIR] > ls_phi_j.csv   (docs/fidelity.md "phi_J")
set -euo pipefail
dir=${1:-/work/ref/results/fluid/n~2000}; bin=$(dirname "$0")/../bin; tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "rate,unit,seed,phi_J,z,verdict,collisions_per_s"
for s in 1 2 3 4 5; do
  for ru in "0.1 vrms" "0.1 thermal" "0.01 vrms" "0.01 thermal"; do
    set -- $ru
    "$bin"/ls-compress --rate $1 --rate-unit $2 --rescale cycle "$dir"/phi0.45_seed$s.h5 -o "$tmp"/o.h5 2>"$tmp"/err.txt >/dev/null
    tail -1 "$tmp"/err.txt | /usr/bin/python3 -c "
import sys,json; d=json.loads(sys.stdin.read()); w=d['work']
print('$1,$2,$s,%.5f,%.3f,%s,%.0f' % (w['phi'], w['contacts']['z'], w.get('rigidity',{}).get('verdict', d.get('status')), w['collisions_per_s']))"
  done
done
