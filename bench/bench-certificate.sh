#!/usr/bin/env bash
# force-balance's infeasibility certificate (issue 27; lib/force_witness.hpp): its knob,
# --certificate-every R (rounds between tries; each try costs about one round), against run
# time, on N = 2000 Fig. 4 states after the DEM (T = 200, the study's protocol, from the
# committed states), each tested at a mu where no network exists:
#   noload    0.58 seed 8, zeta_n 30, mu 10 (unjammed by both rules), tested at mu 10: no
#             balanced network carries a load (the certificate with margin 1, at round 0)
#   stalled   0.58 seed 2, zeta_n 30, mu 10 (jammed by the clock rule), tested at mu 10: the
#             witness stalls at a violation of ~10 (the LP did not decide it in 51 min, session 17)
#   jammed    0.61 seed 1, zeta_n 3, mu 10 (jammed), tested at mu 0.01 and 0.1, below its mu_min
# Per case and R (RS, default "5 25 100 0"; 0 = never, the LP then decides within LIMIT s):
# verdict, rounds, certificate tries, margin, median wall time of RUNS runs (default 3), LP solves.
# Usage: bench/bench-certificate.sh [RUNS] [CASES]   Markdown on stdout. STATES=DIR keeps the DEM states.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
RUNS=${1:-3} CASES=${2:-"noload stalled jammed"} RS=${RS:-"5 25 100 0"} LIMIT=${LIMIT:-300}
ARCHIVE=validation/n2000/states
PY=/usr/bin/python3
if [[ -n ${STATES:-} ]]; then mkdir -p "$STATES"; dir=$STATES; else dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT; fi

dem_state() {  # PHI SEED ZETA MU -> the DEM final state's path (made once)
  local f="$dir/dem-$1-$2-z$3-mu$4.h5"
  if [[ ! -f $f ]]; then
    sj-convert --frame -1 --format h5md "$ARCHIVE/phi~$1/seed~$2/dgamma~1e-5.h5md" -o "$dir/start.h5" 2>/dev/null
    dem-friction --mu "$4" --zeta-n "$3" --compress 1e-05 --dgamma 5e-05 --time 200 --record-every 10 \
      --normal-force linear --sliding lammps "$dir/start.h5" -o "$f" 2>/dev/null
  fi
  echo "$f"
}

echo "| case | test mu | --certificate-every | verdict | rounds | tries | margin | LP solves | wall s (median of $RUNS) |"
echo "|---|---|---|---|---|---|---|---|---|"
row() {  # LABEL FILE MU
  local label=$1 f=$2 mu=$3
  for r in $RS; do
    local times=() out=""
    for ((k = 0; k < RUNS; k++)); do
      local t0 t1
      t0=$(date +%s.%N)
      if timeout "$LIMIT" force-balance --mu "$mu" --contacts-from file --guess file --certificate-every "$r" \
          --format json "$f" -o "$dir/b.json" 2>/dev/null; then
        out=$($PY -c "
import json; b = json.load(open('$dir/b.json'))['frames'][0]; w = b['witness']
print('%s | %d | %d | %.3g | %d' % (b['verdict'], w['rounds'], w['certificate_tries'], w['certificate_margin'], b['lp_solves']))")
      else
        out="timeout (${LIMIT} s) | - | - | - | -"
      fi
      t1=$(date +%s.%N)
      times+=("$($PY -c "print($t1 - $t0)")")
      [[ $out == timeout* ]] && break   # one timeout is enough
    done
    echo "| $label | $mu | $r | $out | $($PY -c "import statistics, sys; print('%.2f' % statistics.median(map(float, sys.argv[1:])))" "${times[@]}") |"
  done
}
for c in $CASES; do
  case $c in
    noload) row "0.58 seed 8, zeta_n 30, mu 10" "$(dem_state 0.58 8 30 10)" 10 ;;
    stalled) row "0.58 seed 2, zeta_n 30, mu 10" "$(dem_state 0.58 2 30 10)" 10 ;;
    jammed)
      f=$(dem_state 0.61 1 3 10)
      row "0.61 seed 1, zeta_n 3, mu 10" "$f" 0.01
      row "0.61 seed 1, zeta_n 3, mu 10" "$f" 0.1 ;;
    *) echo "unknown case $c" >&2; exit 2 ;;
  esac
done
