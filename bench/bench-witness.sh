#!/usr/bin/env bash
# force-balance's witness search (lib/force_witness) at N = 2000, from geometry alone: the
# frictionless steady states of Fig. 4 (the committed 1e-5 states, seed 1, last snapshot,
# contacts r < sigma + 1e-5), --mu MU --guess uniform. Its cost is one sparse Cholesky
# factorisation of A A^T and one solve per Douglas-Rachford round; its error measure the
# returned network's balance residual (accepted below 1e-9 of the mean normal force).
# Per state: verdict, rounds, residual, median wall time of RUNS runs (default 3). With OLD=path
# to another force-balance binary, both are run alternately on the same state (A/B in one run:
# the ratio is the measure on a noisy machine). ANDERSON="0 3 5 10" sweeps the new binary's
# --anderson memory (the knob: rounds and time against it; default: the tool's default only).
# Usage: bench/bench-witness.sh [RUNS] [PHIS] [MU]   Markdown on stdout.
#   e.g. OLD=/tmp/old/force-balance bench/bench-witness.sh 3 "0.61 0.58" 1
#        ANDERSON="0 5" bench/bench-witness.sh 3 0.58
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${1:-3} PHIS=${2:-"0.61 0.58"} MU=${3:-1}
ARCHIVE=validation/n2000/states
PY=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Variants: "binary|memory" (memory empty: the binary's default).
bins=()
for m in ${ANDERSON:-""}; do bins+=("$PWD/bin/force-balance|$m"); done
[[ ${#bins[@]} -eq 0 ]] && bins=("$PWD/bin/force-balance|")
[[ -n ${OLD:-} ]] && bins+=("$OLD|")

run() {  # VARIANT STATE -> "verdict decided-by rounds residual seconds"
  local bin=${1%|*} memory=${1#*|} extra=()
  [[ -n $memory ]] && extra=(--anderson "$memory")
  "$bin" "${extra[@]}" --mu "$MU" --guess uniform --contacts-from geometric --tol 1e-5 --format json "$2" -o "$tmp/out.json" \
    2>"$tmp/err" || { echo "bench-witness: $bin failed on $2: $(tail -1 "$tmp/err")" >&2; exit 1; }
  $PY - "$tmp/out.json" "$tmp/err" <<'P'
import json, sys
summary = json.loads(open(sys.argv[2]).read().strip().splitlines()[-1])
w = json.load(open(sys.argv[1]))["frames"][0].get("witness", {})
by = "witness" if w.get("found") or w.get("infeasible") else "LP"
print(summary["work"]["verdict"], by, w.get("rounds", 0),
      "%.1e" % max(summary["error"]["residual_force"], summary["error"]["residual_torque"]),
      "%.2f" % summary["wall_s"])
P
}

echo "| state | binary | verdict | decided by | witness rounds | residual | wall s (median of $RUNS) |"
echo "|---|---|---|---|---:|---:|---:|"
for phi in $PHIS; do
  state=$ARCHIVE/phi~$phi/seed~1/dgamma~1e-5.h5md
  declare -A times=() last=()
  for ((r = 0; r < RUNS; r++)); do
    for b in "${bins[@]}"; do
      read -r verdict by rounds residual secs < <(run "$b" "$state")
      times[$b]+="$secs "
      last[$b]="$verdict | $by | $rounds | $residual"
    done
  done
  for b in "${bins[@]}"; do
    med=$(echo "${times[$b]}" | tr ' ' '\n' | grep . | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
    name=new; [[ ${b%|*} == "${OLD:-}" ]] && name=old
    [[ -n ${b#*|} ]] && name+=", --anderson ${b#*|}"
    echo "| $phi, mu = $MU | $name | ${last[$b]} | $med |"
  done
  unset times last
done
