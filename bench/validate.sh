#!/usr/bin/env bash
# Long physics checks that do not belong in `make test` (minutes, not seconds).
# gen-hs: the N = 2000 equation of state at phi = 0.45 over three seeds against
# Carnahan-Starling, each within 3 standard errors.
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
exit $fail
