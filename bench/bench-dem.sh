#!/usr/bin/env bash
# dem-friction benchmark: (1) the error against run time: the energy-balance error
# max_t |E + W - E(0)| / E(0) and wall seconds as --dt halves, from a violent start (random
# overlapping centres at phi = 0.64, no compression, no strain step, T = 10), for the pure
# drift (zeta = 0, mu = 0: W = 0), with friction and sliding (mu = 1), and with damping too
# (zeta_n = 3, mu = 1); second order shows as a ratio ~4 per halving. (2) The paper's run:
# a jammed packing (phi = 0.66, minimised by aqs-shear), strain step 5e-5, T = 100 at the
# default step, with and without damping.
# Usage: bench/bench-dem.sh [N]     (prints a Markdown table on stdout)
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
N=${1:-2000}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
random_xyz() { /usr/bin/python3 scripts/random_centres.py "$@"; }  # N phi seed file
row() {  # label, then the dem-friction arguments; prints one table row from the summary
  local label=$1; shift
  dem-friction "$@" -o "$tmp/out.h5" 2> "$tmp/err"
  tail -n 1 "$tmp/err" | /usr/bin/python3 -c "
import json,sys; d=json.loads(sys.stdin.read()); e=d['error']; w=d['work']
print(f\"| $label | {e['dt']:.4g} | {w['steps']} | {e['energy_balance']:.3e} | {w['verdict']} | {d['wall_s']:.2f} |\")"
}
# The violent start has no verdict worth printing: the error and the wall time only.
sweep_row() {
  local label=$1 prev=$2; shift 2
  dem-friction "$@" -o "$tmp/out.h5" 2> "$tmp/err"
  tail -n 1 "$tmp/err" | /usr/bin/python3 -c "
import json,sys; d=json.loads(sys.stdin.read()); e=d['error']; w=d['work']; p='$prev'
r = f\"{float(p) / e['energy_balance']:.2f}\" if p else ''
print(f\"| $label | {e['dt']:.4g} | {w['steps']} | {e['energy_balance']:.3e} | {r} | {d['wall_s']:.2f} |\")
print(e['energy_balance'], file=open('$tmp/prev', 'w'))"
}

echo "# dem-friction benchmark, $(date -u +%F), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo
echo "## Energy-balance error against run time, N = $N, random overlapping centres at phi = 0.64, T = 10"
echo
random_xyz "$N" 0.64 1 "$tmp/random064.xyz"
echo "| model | dt | steps | max abs(E + W - E0) / E0 | ratio to dt x 2 | wall s |"
echo "|---|---:|---:|---:|---:|---:|"
for model in "--mu 0" "--mu 1" "--mu 1 --zeta-n 3"; do
  prev=""
  for dt in 0.016 0.008 0.004 0.002; do
    sweep_row "$model" "$prev" $model --dt $dt --time 10 --compress 0 --strain-step 0 "$tmp/random064.xyz"
    prev=$(cat "$tmp/prev")
  done
done
echo
echo "## The paper's run: jammed packing (phi = 0.66), strain step 5e-5, T = 100, default dt"
echo
random_xyz "$N" 0.66 7 "$tmp/random066.xyz"
aqs-shear --strain 0 --ftol 1e-12 "$tmp/random066.xyz" -o "$tmp/jammed.h5" 2>/dev/null
echo "| model | dt | steps | max abs(E + W - E0) / E0 | verdict | wall s |"
echo "|---|---:|---:|---:|---|---:|"
for model in "--mu 0" "--mu 1" "--mu 1 --zeta-n 3" "--mu 1 --zeta-n 30"; do
  row "$model" $model "$tmp/jammed.h5"
done
