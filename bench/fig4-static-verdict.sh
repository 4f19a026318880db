#!/usr/bin/env bash
# Issue 26: does the jamming verdict depend on how long the DEM run is watched? For each
# frictionless steady state of the default study (results/shear/.../mu~0/...: run `make study`
# first), dem-friction as the study runs it (diameters x (1 + 1e-5), strain step 5e-5, from rest)
# for several durations T, then two verdicts on the final state:
#   dem:    dem-friction's own (stress >= 0.1 of its initial value and Z >= 0.5 Z0 over the last
#           tenth of the run): a verdict of the clock;
#   static: force-balance --mu MU on the final state's own contact list, exact balance: can the
#           contacts carry a balanced network at the run's mu (a property of the state alone)?
# and the final kinetic / elastic energy. One row per (phi, seed, zeta_n, mu, T); TSV on stdout.
# The static test gets LIMIT seconds (default 60); beyond, its verdict is "timeout".
# Usage: bench/fig4-static-verdict.sh [N] [PHIS] [MUS] [DAMPINGS] [TIMES] [SEEDS]
#   e.g. bench/fig4-static-verdict.sh 256 "0.58 0.61" "1 10" "0 3" "10 20 50 200" "1 2 3"
# STATES=validation/n2000/states: start from the committed N = 2000 states instead
# (STATES/phi~PHI/seed~S/dgamma~FROM.h5md, FROM = 1e-5 by default: the DEM's input of
# config/reference.yaml), for whatever (phi, seed) has one; the others are skipped.
# Columns beyond the verdicts: stress_ratio and z_ratio (dem-friction's criterion: the last
# tenth's stress over the initial stress, final Z over Z0), surviving_fraction (contacts of the
# start still touching at the end), kinetic_per_sphere (translational + rotational, final),
# witness (force-balance --guess: found = a balanced network near the DEM's own forces, the
# verdict without an LP; not found = the LP decided) and its seconds. GUESS=none: LP only.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
N=${1:-256} PHIS=${2:-"0.58 0.61"} MUS=${3:-"1 10"} DAMPINGS=${4:-"0 3"} TIMES=${5:-"10 20 50 200"} SEEDS=${6:-"1 2 3"}
PY=/usr/bin/python3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
printf 'n\tphi\tseed\tzeta_n\tmu\ttime\tdem_verdict\tstatic_verdict\tcontacts\tkinetic_over_elastic\tstress_ratio\tz_ratio\tsurviving_fraction\tkinetic_per_sphere\tdem_s\tstatic_s\twitness\twitness_s\n'
for phi in $PHIS; do
  for seed in $SEEDS; do
    if [[ -n ${STATES:-} ]]; then
      ss=$STATES/phi~$phi/seed~$seed/dgamma~${FROM:-1e-5}.h5md
      [[ -f $ss ]] || { echo "skipped: no $ss" >&2; continue; }
    else
      ss=results/shear/n~$N/phi~$phi/dgamma~5e-5/mu~0/damping~0/seed~$seed.h5md
      [[ -f $ss ]] || { echo "missing $ss (run make study)" >&2; exit 66; }
    fi
    sj-convert --frame -1 --format h5md "$ss" -o "$dir/start.h5" 2>/dev/null
    for z in $DAMPINGS; do
      for mu in $MUS; do
        for T in $TIMES; do
          every=$($PY -c "print('%g' % ($T / 20))")
          t0=$(date +%s.%N)
          dem-friction --mu "$mu" --zeta-n "$z" --compress 1e-05 --dgamma 5e-05 --time "$T" --record-every "$every" \
            --normal-force linear --sliding lammps "$dir/start.h5" -o "$dir/d.h5" 2>/dev/null
          t1=$(date +%s.%N)
          rm -f "$dir/b.json"
          # A near-degenerate LP can take minutes: give up after LIMIT s (default 60), "timeout".
          timeout "${LIMIT:-60}" force-balance --mu "$mu" --contacts-from file --guess "${GUESS:-auto}" --format json "$dir/d.h5" -o "$dir/b.json" \
            2>/dev/null || true
          t2=$(date +%s.%N)
          $PY - "$dir/d.h5" "$dir/b.json" "$N" "$phi" "$seed" "$z" "$mu" "$T" "$t0" "$t1" "$t2" <<'PY'
import json, sys, h5py
import os
d = h5py.File(sys.argv[1], "r")
b = json.load(open(sys.argv[2]))["frames"][0] if os.path.exists(sys.argv[2]) else {"verdict": "timeout", "contacts": -1}
n, phi, seed, z, mu, T, t0, t1, t2 = sys.argv[3:]
rec = [r for r in json.loads(d["parameters/provenance"][()]) if r.get("tool") == "dem-friction"][-1]
ke = d["series/kinetic_energy/value"][-1] + d["series/rotational_energy/value"][-1]  # per sphere already (lib/dem_run.hpp)
el = d["series/energy/value"][-1] - ke
w = rec["result"]["work"]
c = w["criterion"]
ratio = lambda a, b: "%.4g" % (a / b) if b else "nan"
print("\t".join([n, phi, seed, z, mu, T, w["verdict"], b["verdict"], str(b["contacts"]),
                 "%.3g" % (ke / el if el > 0 else float("nan")), ratio(c["stress_final"], c["stress_initial"]),
                 ratio(c["z_final"], c["z_initial"]), ratio(w["surviving_contacts"], w["initial_contacts"]),
                 "%.3g" % ke, "%.1f" % (float(t1) - float(t0)), "%.2f" % (float(t2) - float(t1)),
                 ("found" if b["witness"]["found"] else "certified" if b["witness"].get("infeasible") else "not found") if b.get("witness") else "none",
                 "%.2f" % b["witness"]["seconds"] if b.get("witness") else "nan"]))
PY
        done
      done
    done
  done
done
