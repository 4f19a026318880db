#!/usr/bin/env bash
# force-balance benchmark (issue 27): the polygonal friction cone's error against run time.
# The state: a frictional packing jammed by dem-compress (mu = 1, gen-hs start at phi 0.45),
# contacts geometric with --tol 1e-4 (Z ~ 3.9: it needs friction, mu_min ~ 1.2). Per N and
# facet count K = 4 .. 64:
#   N <= FIND_MAX (default 256): --find-mu --mu-rtol 1e-3, RUNS runs (default 3): the bracket
#     of the true mu_min, [circumscribed lo, inscribed hi], its relative gap (~ pi^2 / (2 K^2)
#     + rtol), LP solves, simplex iterations, wall time (median);
#   larger N: one feasibility test at --mu TEST_MU (default 2, feasible), one run each (they
#     take minutes), and the frictionless test of a jammed harmonic packing of the same N
#     (random centres at phi 0.66 minimised by aqs-shear), the issue's reference case.
# And the witness (--guess, lib/force_witness) against the LP on a DEM final state: the jammed
# harmonic packing run by dem-friction (mu = 1, zeta_n = 3, T = 50), tested at its own mu from
# its own forces (rounds of alternating projections, seconds) and by the LP alone (--guess none).
# Usage: bench/bench-force-balance.sh [SIZES] [RUNS]    e.g. bench/bench-force-balance.sh "256 2000" 3
# CASES (default "polygon jammed dem"; also "mu-search": --find-mu by the LP against
# --mu-search witness at 300 / 1000 / 3000 rounds, the bracket columns then the true cone's): which rows to run.
# Markdown on stdout. STATES=DIR keeps the generated states there (a second run reuses them).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
SIZES=${1:-256} RUNS=${2:-3}
FIND_MAX=${FIND_MAX:-256} TEST_MU=${TEST_MU:-2}
PY=/usr/bin/python3
if [[ -n ${STATES:-} ]]; then mkdir -p "$STATES"; dir=$STATES; else dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT; fi

state() {  # N -> the frictional state's path (made once)
  local n=$1 f="$dir/dem-n$1.h5"
  if [[ ! -f $f ]]; then
    gen-hs -n "$n" --phi 0.45 --equil-sweeps 1000 --sweeps 0 --seed 5 -o "$dir/fluid-n$n.h5" 2>/dev/null
    dem-compress --mu 1 --zeta-n 3 --eta 0.3 --growth-rate 1e-3 "$dir/fluid-n$n.h5" -o "$f" 2>/dev/null
  fi
  echo "$f"
}
jammed() {  # N -> a jammed harmonic packing (frictionless reference)
  local n=$1 f="$dir/jammed-n$1.h5"
  if [[ ! -f $f ]]; then
    $PY scripts/random_centres.py "$n" 0.66 3 "$dir/centres-n$n.xyz"
    aqs-shear --strain 0 --tol 1e-3 --contacts 0 "$dir/centres-n$n.xyz" -o "$f" 2>/dev/null
  fi
  echo "$f"
}
dem_final() {  # N -> the DEM final state of the jammed harmonic packing
  local n=$1 f="$dir/dem-final-n$1.h5"
  [[ -f $f ]] || dem-friction --mu 1 --zeta-n 3 --time 50 "$(jammed "$n")" -o "$f" 2>/dev/null
  echo "$f"
}
# Runs force-balance RUNS times with the given options; prints one Markdown row (median wall).
row() {
  local label=$1 runs=$2; shift 2
  for _ in $(seq "$runs"); do force-balance --format json "$@" -o "$dir/out.json" 2>&1 >/dev/null | tail -n 1; done |
    $PY -c "
import json, statistics, sys
r = [json.loads(l) for l in sys.stdin if l.startswith('{')]
fr = json.load(open('$dir/out.json'))['frames'][0]
g = lambda x: '-' if x is None else '%.4g' % x
w = fr.get('witness')
ex = fr.get('exact') or {}
lo = ex['lo'] if ex.get('lo') is not None else fr['circumscribed']['lo']  # the true cone's bracket (--mu-search witness)
hi = ex['hi'] if ex.get('hi') is not None else fr['inscribed']['hi']
print('| $label | %d | %d | %s | %s | %s | %s | %d | %d | %s | %.2f |' % (fr['n'], fr['lp_contacts'], fr['verdict'],
      g(lo), g(hi), g(fr['mu_min_relative_gap']), fr['lp_solves'],
      fr['iterations'], ('%d tests: %d found, %d certified' % (fr['mu_search']['tests'], fr['mu_search']['found'],
      fr['mu_search']['certified'])) if fr.get('mu_search') else '-' if not w else
      ('%d rounds, %.1e' % (w['rounds'], fr['residual_force']) if w['found'] else 'not found'),
      statistics.median(x['wall_s'] for x in r)))"
}

echo "### force-balance: polygon gap against wall time ($(date -u +%F), $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg); CLP $(pkg-config --modversion clp 2>/dev/null || echo '?'))"
echo
echo "| case | N | LP contacts | verdict | circ. lo | insc. hi | rel. gap | LP solves | iterations | witness (residual) | wall s (median) |"
echo "|---|---:|---:|---|---:|---:|---:|---:|---:|---|---:|"
CASES=${CASES:-polygon jammed dem}
for n in $SIZES; do
  s=$(state "$n")
  runs=$(( n <= FIND_MAX ? RUNS : 1 ))
  for k in 4 8 16 32 64; do
    [[ " $CASES " == *" polygon "* ]] || break
    if (( n <= FIND_MAX )); then
      row "find-mu, K = $k" "$RUNS" --find-mu --mu-rtol 1e-3 --facets "$k" --contacts-from geometric --tol 1e-4 "$s"
    else
      row "mu = $TEST_MU, K = $k" 1 --mu "$TEST_MU" --facets "$k" --contacts-from geometric --tol 1e-4 "$s"
    fi
  done
  if [[ " $CASES " == *" jammed "* ]]; then
    row "jammed, mu = 0, LP" "$runs" --mu 0 --guess none "$(jammed "$n")"
    row "jammed, mu = 0, from its harmonic forces" "$runs" --mu 0 --guess file "$(jammed "$n")"
  fi
  if [[ " $CASES " == *" dem "* ]]; then
    row "DEM final, mu = 1, LP K = 16" "$runs" --mu 1 --guess none "$(dem_final "$n")"
    row "DEM final, mu = 1, from its forces" "$runs" --mu 1 --guess file "$(dem_final "$n")"
  fi
  # --find-mu on the frictional packing's own contacts and forces: the LP search (K = 16) against
  # the witness search (the true cone's bracket) at R rounds of each Douglas-Rachford search.
  if [[ " $CASES " == *" mu-search "* ]]; then
    (( n <= FIND_MAX )) && row "find-mu, LP K = 16, file contacts" "$runs" --find-mu --guess none "$s"
    for r in 300 1000 3000; do
      row "find-mu, witness, $r rounds" "$runs" --find-mu --mu-search witness --witness-rounds "$r" --dual-rounds "$r" "$s"
    done
  fi
done
