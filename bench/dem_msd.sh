#!/usr/bin/env bash
# Issue 28 (docs/fidelity.md rows 29 and 42): how far the spheres move during the DEM. The paper:
# "the spheres do not move significantly during any of these simulations (with mean squared
# displacements less than 1e-4)", and shear-jammed states form "with negligible rearrangement",
# unlike isotropic frictional jamming.
#   SJ/SS rows: dem-friction as Fig. 4 runs it (diameters x (1 + 1e-5), strain step 5e-5, from
#     rest, T = 200, --normal-force linear --sliding lammps) on the committed N = 2000 states
#     (STATES/phi~PHI/seed~S/dgamma~1e-5.h5md, Fig. 4's caption), its summary's work.msd (the
#     mean squared non-affine displacement since the start, sigma^2; final and largest recorded).
#   ISO rows: dem-compress with config/reference.yaml's dem.iso options (zeta_n 3, eta 0.3, growth
#     1e-4, pressure 1e-4) from a phi = 0.45 fluid of the same N, its work.msd from the fluid to
#     the jammed packing.
# Usage: bench/dem_msd.sh [PHIS] [SEEDS] [MUS] [DAMPINGS] [ISO_FLUIDS...] > dem_msd.tsv
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
STATES=${STATES:-validation/n2000/states}
PHIS=${1:-"0.55 0.58 0.59 0.61 0.627"} SEEDS=${2:-"1 2 3"} MUS=${3:-"0.01 1 100"} DAMPINGS=${4:-"0 3 30"}
shift $(( $# < 4 ? $# : 4 ))
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
field() { tail -1 "$dir/err" | /usr/bin/python3 -c "import sys, json; d = json.load(sys.stdin); print($1)"; }
printf 'run\tphi\tseed\tmu\tzeta_n\tverdict\tz_initial\tz_final\tsurviving_fraction\tmsd_final\tmsd_max\tseconds\n'
for phi in $PHIS; do
  for seed in $SEEDS; do
    ss=$STATES/phi~$phi/seed~$seed/dgamma~1e-5.h5md
    [[ -f $ss ]] || { echo "dem_msd: skipped, no $ss" >&2; continue; }
    for z in $DAMPINGS; do
      for mu in $MUS; do
        t0=$(date +%s.%N)
        dem-friction --mu "$mu" --zeta-n "$z" --compress 1e-05 --dgamma 5e-05 --time 200 --record-every 10 \
          --normal-force linear --sliding lammps "$ss" -o "$dir/d.h5" 2> "$dir/err"
        printf 'dem\t%s\t%s\t%s\t%s\t%s\t%.3f\t%.3f\t%.4f\t%.3e\t%.3e\t%.1f\n' "$phi" "$seed" "$mu" "$z" \
          "$(field "d['work']['verdict']")" "$(field "d['work']['criterion']['z_initial']")" \
          "$(field "d['work']['criterion']['z_final']")" \
          "$(field "d['work']['surviving_contacts'] / max(1, d['work']['initial_contacts'])")" \
          "$(field "d['work']['msd']['final']")" "$(field "d['work']['msd']['max']")" \
          "$(/usr/bin/python3 -c "print($(date +%s.%N) - $t0)")"
      done
    done
  done
done
for fluid in "$@"; do
  for mu in ${ISO_MUS:-10}; do
    t0=$(date +%s.%N)
    dem-compress --mu "$mu" --zeta-n 3 --eta 0.3 --growth-rate 1e-4 --pressure 1e-4 "$fluid" -o "$dir/iso.h5" 2> "$dir/err"
    printf 'iso\t0.45\t%s\t%s\t3\tjammed\t0\t%.3f\t0\t%.3e\t%.3e\t%.1f\n' "$(basename "$fluid")" "$mu" \
      "$(field "d['work']['contact_number']")" "$(field "d['work']['msd']")" "$(field "d['work']['msd']")" \
      "$(/usr/bin/python3 -c "print($(date +%s.%N) - $t0)")"
  done
done
