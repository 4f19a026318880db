#!/usr/bin/env bash
# Issue 26.4: does the start of the DEM move the lower density limit of frictional jamming?
# Fig. 4's runs start from the d_gamma = 1e-5 states (its caption), compressed by 1 + 1e-5 and
# given a strain step of 5e-5 (Methods; SI). The paper states other starts too: "The data for
# frictional simulations (Fig. 4) is for d_gamma = 5e-5" (Methods), and the compression is "by
# tol", the tolerance read off g(r). Variants (name: state, --dgamma, --compress):
#   caption    1e-5 state, 5e-5, 1e-5   (the study's runs, for reference)
#   methods    5e-5 state, 5e-5, 1e-5   (the Methods' d_gamma)
#   gr_tol     5e-5 state, 5e-5, TOL    (compressed by the tolerance g(r) gives at 5e-5:
#                                         validation/n2000/gofr_power_law.csv's cutoff per density)
#   no_step    1e-5 state, 0,    1e-5   (compression alone)
#   small_step 1e-5 state, 1e-5, 1e-5
#   ladder     2.5e-6 state, 5e-5, 1e-5 (the 1e-5 state sheared on at 2.5e-6 for 0.1,
#                                        bench/dgamma-ladder.sh, STATES/.../ladder~2.5e-6.h5md:
#                                        does the state's own d_gamma move the limit?)
#   ladder_no_step  2.5e-6 state, 0, 1e-5 (the same without the opening strain step)
# dem-friction as Fig. 4 runs it otherwise (from rest, T = 200, --normal-force linear --sliding
# lammps), the clock verdict (it agreed with the static test in 206 of 206 decided N = 2000
# states, fidelity "Up to 10 configurations per point"). One row per run, TSV on stdout.
# STATIC=1 adds the static verdict too (force-balance --mu MU on the final state's contacts,
# witness first, LIMIT seconds, default 240; bench/fig4-static-verdict.sh's rule) as a last
# column static_verdict (feasible / infeasible / timeout).
# Usage: bench/fig4_start_variants.sh [PHIS] [SEEDS] [MUS] [DAMPINGS] [VARIANTS]
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
STATES=${STATES:-validation/n2000/states}
PHIS=${1:-"0.57 0.58 0.59"} SEEDS=${2:-"1 2 3 4 5 6 7 8"} MUS=${3:-10} DAMPINGS=${4:-"0 3 30"}
VARIANTS=${5:-"caption methods gr_tol no_step small_step"}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
# The g(r) cutoff of the 5e-5 states per density (the x where g(r) leaves its power law); a
# density without its own reading (0.57) gets the log-linear interpolation of its neighbours.
gr_tol() {
  /usr/bin/python3 -c "
import csv, math, sys
t = {float(r['phi']): float(r['tol_from_gofr']) for r in csv.DictReader(l for l in open('validation/n2000/gofr_power_law.csv')
     if not l.startswith('#')) if r['dgamma'] == '5e-5'}
p = $1
if p in t:
    print(t[p])
else:
    lo, hi = max(x for x in t if x < p), min(x for x in t if x > p)
    print('%.4g' % math.exp(math.log(t[lo]) + (math.log(t[hi]) - math.log(t[lo])) * (p - lo) / (hi - lo)))
    print('fig4_start_variants: no g(r) cutoff at phi %g; interpolated between %g and %g' % (p, lo, hi), file=sys.stderr)"
}
field() { tail -1 "$dir/err" | /usr/bin/python3 -c "import sys, json; d = json.load(sys.stdin); print($1)"; }
printf 'variant\tphi\tseed\tmu\tzeta_n\tstate_dgamma\tdgamma\tcompress\tverdict\tz_initial\tz_final\tstress_ratio\tsurviving_fraction\tmsd_final\tseconds%s\n' \
  "$([[ -n ${STATIC:-} ]] && printf '\tstatic_verdict')"
for phi in $PHIS; do
  for seed in $SEEDS; do
    for v in $VARIANTS; do
      file=
      case $v in
        caption) sd=1e-5 dg=5e-05 c=1e-05 ;;
        methods) sd=5e-5 dg=5e-05 c=1e-05 ;;
        gr_tol) sd=5e-5 dg=5e-05 c=$(gr_tol "$phi") ;;
        no_step) sd=1e-5 dg=0 c=1e-05 ;;
        small_step) sd=1e-5 dg=1e-05 c=1e-05 ;;
        ladder) sd=2.5e-6 dg=5e-05 c=1e-05 file=ladder~2.5e-6 ;;
        ladder_no_step) sd=2.5e-6 dg=0 c=1e-05 file=ladder~2.5e-6 ;;
        *) echo "fig4_start_variants: unknown variant $v" >&2; exit 64 ;;
      esac
      ss=$STATES/phi~$phi/seed~$seed/${file:-dgamma~$sd}.h5md
      [[ -f $ss ]] || { echo "fig4_start_variants: skipped, no $ss" >&2; continue; }
      for z in $DAMPINGS; do
        for mu in $MUS; do
          t0=$(date +%s.%N)
          dem-friction --mu "$mu" --zeta-n "$z" --compress "$c" --dgamma "$dg" --time 200 --record-every 10 \
            --normal-force linear --sliding lammps "$ss" -o "$dir/d.h5" 2> "$dir/err"
          printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%.3f\t%.3f\t%.4f\t%.4f\t%.3e\t%.1f\n' "$v" "$phi" "$seed" "$mu" "$z" \
            "$sd" "$dg" "$c" "$(field "d['work']['verdict']")" "$(field "d['work']['criterion']['z_initial']")" \
            "$(field "d['work']['criterion']['z_final']")" \
            "$(field "d['work']['criterion']['stress_final'] / d['work']['criterion']['stress_initial'] if d['work']['criterion']['stress_initial'] else 0")" \
            "$(field "d['work']['surviving_contacts'] / max(1, d['work']['initial_contacts'])")" \
            "$(field "d['work']['msd']['final']")" "$(/usr/bin/python3 -c "print($(date +%s.%N) - $t0)")" | tr -d '\n'
          if [[ -n ${STATIC:-} ]]; then
            rm -f "$dir/b.json"
            timeout "${LIMIT:-240}" force-balance --mu "$mu" --contacts-from file --guess auto --format json "$dir/d.h5" \
              -o "$dir/b.json" 2> /dev/null || true
            printf '\t%s' "$( [[ -s $dir/b.json ]] && /usr/bin/python3 -c "import json; print(json.load(open('$dir/b.json'))['frames'][0]['verdict'])" || echo timeout)"
          fi
          printf '\n'
        done
      done
    done
  done
done
