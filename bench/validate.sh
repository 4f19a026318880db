#!/usr/bin/env bash
# Long physics checks that do not belong in `make test` (minutes, not seconds).
# gen-hs: the N = 2000 equation of state at phi = 0.45 over three seeds against
# Carnahan-Starling, each within 3 standard errors; aqs-shear against LAMMPS in steady state.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
for seed in 1 2 3; do
  gen-hs -n 2000 --phi 0.45 --equil-sweeps 1000 --sweeps 4000 --seed $seed -o "$tmp/f.h5" 2> "$tmp/err"
  tail -n 1 "$tmp/err" | /usr/bin/python3 -c "
import json, sys
e = json.loads(sys.stdin.read())['error']
ok = abs(e['reduced_pressure'] - e['carnahan_starling']) < 3 * e['reduced_pressure_error']
print(f\"seed $seed: P = {e['reduced_pressure']:.4f} +- {e['reduced_pressure_error']:.4f}, CS {e['carnahan_starling']:.4f}: {'ok' if ok else 'FAIL'}\")
sys.exit(0 if ok else 1)" || fail=1
done

# aqs-shear against LAMMPS in steady state: N = 500 at phi = 0.58, sheared to strain 1 by
# aqs-shear, then 0.2 more strain (4000 steps of 5e-5) in both codes from that state. The
# trajectories decorrelate after the first plastic events, so the test is on averages: the
# mean shear stress before minimisation must agree within 3 combined standard errors
# (20 block averages each).
if [[ -x /usr/bin/lmp ]]; then
  gen-hs -n 500 --phi 0.58 --seed 11 -o "$tmp/hs.h5" 2>/dev/null
  aqs-shear --strain 1 "$tmp/hs.h5" -o "$tmp/ss.h5" 2>/dev/null
  aqs-shear --strain 0.2 "$tmp/ss.h5" -o "$tmp/ours.h5" --series "$tmp/ours.csv" 2>/dev/null
  scripts/lammps_aqs.py "$tmp/ss.h5" --dgamma 5e-5 --steps 4000 --out "$tmp/lmp.csv" >/dev/null
  /usr/bin/python3 - "$tmp/ours.csv" "$tmp/lmp.csv" <<'PY' || fail=1
import sys, numpy as np
o = np.genfromtxt(sys.argv[1], delimiter=",", names=True, skip_header=1)["shear_stress_before"][1:]
l = np.genfromtxt(sys.argv[2], delimiter=",", names=True)["shear_stress_before"][1:]
def est(x):
    b = x[: len(x) // 20 * 20].reshape(20, -1).mean(axis=1)
    return b.mean(), b.std(ddof=1) / np.sqrt(len(b))
(mo, eo), (ml, el) = est(o), est(l)
ok = abs(mo - ml) < 3 * np.hypot(eo, el)
print(f"steady-state stress before minimisation: aqs-shear {mo:.4e} +- {eo:.1e}, LAMMPS {ml:.4e} +- {el:.1e}: {'ok' if ok else 'FAIL'}")
sys.exit(0 if ok else 1)
PY
fi
exit $fail
