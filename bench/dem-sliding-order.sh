#!/usr/bin/env bash
# The order of the energy balance in dt for the two sliding rules (dem-friction --sliding), on
# the run the study makes (Fig. 4): a frictionless steady state's last frame, diameters x
# (1 + 1e-5), strain step 5e-5, mu = 0.01, zeta_n = 3 (zeta_t = 1.5), the SI's linear normal
# force, T = 200, at the default step and two halvings of it. --max-balance-error is lifted so
# every run ends and shows its error; the last column is the ratio to the row above (2: first
# order, 4: second).
# Usage: bench/dem-sliding-order.sh STEADY_STATE.h5 [MU]   (Markdown table on stdout)
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
state=${1:?usage: bench/dem-sliding-order.sh STEADY_STATE.h5 [MU]} mu=${2:-0.01}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
sj-convert --frame -1 --format h5md "$state" -o "$tmp/start.h5" 2>/dev/null
echo "| sliding | dt | energy balance / E(0) | ratio | verdict | wall s |"
echo "|---|---|---|---|---|---|"
for rule in cap lammps; do
  dt0=$(dem-friction --mu "$mu" --zeta-n 3 --time 20 --normal-force linear --sliding "$rule" \
        --max-balance-error 100 "$tmp/start.h5" -o "$tmp/o.h5" 2>&1 | tail -n 1 |
        /usr/bin/python3 -c "import json,sys; print(json.loads(sys.stdin.read())['error']['dt'])")
  prev=""
  for f in 1 2 4; do
    dt=$(/usr/bin/python3 -c "print($dt0 / $f)")
    dem-friction --mu "$mu" --zeta-n 3 --time 200 --record-every 1 --normal-force linear --sliding "$rule" \
      --max-balance-error 100 --dt "$dt" "$tmp/start.h5" -o "$tmp/o.h5" 2> "$tmp/err"
    tail -n 1 "$tmp/err" | /usr/bin/python3 -c "
import json,sys; d=json.loads(sys.stdin.read()); e=d['error']; p='$prev'
r = f\"{float(p) / e['energy_balance']:.2f}\" if p else ''
print(f\"| $rule | {e['dt']:.4g} | {e['energy_balance']:.3e} | {r} | {d['work']['verdict']} | {d['wall_s']:.2f} |\")
open('$tmp/prev', 'w').write(repr(e['energy_balance']))"
    prev=$(cat "$tmp/prev")
  done
done
