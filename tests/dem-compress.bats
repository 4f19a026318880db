#!/usr/bin/env bats
# dem-compress: isotropic frictional jamming by growth (the ISO reference of Fig. 4 (d)).
# Physics: a strongly frictional packing jams near random loose packing (Silbert 2010:
# phi_J -> 0.55-0.58 for mu >> 1, Z near the frictional isostatic 4, not 6), isotropic (fabric
# anisotropy at the finite-N noise level, below the sheared states' 0.13 at phi = 0.58), at
# rest and holding its pressure, with the energy balance of the growth kept; the state written
# is the one reported (its packing fraction is phi_J). Refusals: no dissipation, bad values.

bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export FIX="$BATS_FILE_TMPDIR/fix"
  mkdir -p "$FIX"
  gen-hs -n 128 --phi 0.45 --seed 2 --reproducible -o "$FIX/hs045.h5" 2>/dev/null
}

setup() {
  load helpers
  cd "$BATS_TEST_TMPDIR"
}

@test "dem-compress: mu = 10 jams near random loose packing, isotropic, at rest, energy balance kept" {
  run -0 --separate-stderr dem-compress --mu 10 --zeta-n 3 --eta 0.3 --growth-rate 1e-3 "$FIX/hs045.h5" -o iso.h5
  check --summary "$stderr" "0.55 < summary['work']['phi_j'] < 0.60" \
    "3.0 < summary['work']['contact_number'] < 4.5" \
    "summary['work']['pressure'] >= 0.5e-4" "summary['error']['kinetic_ratio'] < 1e-4" \
    "summary['error']['energy_balance'] < 1e-3" "summary['work']['growth_rate'] == 1e-3"
  # The file holds the grown spheres: its packing fraction is the phi_J reported.
  phi=$(summary_field "d['work']['phi_j']")
  run -0 fabric --tol 1e-5 --format json iso.h5 -o f.json
  check --json f.json "abs(js['mean']['phi']['mean'] - $phi) < 1e-12" \
    "js['mean']['anisotropy']['mean'] < 0.09"
  check --h5 iso.h5 "prov[-1]['tool'] == 'dem-compress'" "prov[-1]['options']['mu'] == '10'" \
    "'normal_force' in h5['connectivity/contact_data']"
}

@test "dem-compress: a compression that cannot come to rest, and impossible values, are refused" {
  run -2 --separate-stderr dem-compress --mu 0 "$FIX/hs045.h5" -o o.h5
  [[ "$stderr" == *"never comes to rest"* ]]
  [ ! -e o.h5 ]
  run -2 --separate-stderr dem-compress --mu 1 --zeta-n 3 --growth-rate 0 "$FIX/hs045.h5" -o o.h5
  [[ "$stderr" == *"--growth-rate"* ]]
  run -2 --separate-stderr dem-compress --mu 1 --zeta-n 3 --pressure -1 "$FIX/hs045.h5" -o o.h5
  [[ "$stderr" == *"--pressure"* ]]
  # Too short a run to jam: exit 1 with the state it reached, no output.
  run -1 --separate-stderr dem-compress --mu 1 --zeta-n 3 --max-time 5 "$FIX/hs045.h5" -o o.h5
  [[ "$stderr" == *"not jammed within --max-time 5"* ]]
  [ ! -e o.h5 ]
}
