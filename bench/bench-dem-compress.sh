#!/usr/bin/env bash
# dem-compress benchmark (issue 16 item 4): the knob of isotropic frictional jamming is the
# growth rate g; its results converge as g -> 0. Sweeps g at fixed seeds and prints, per g,
# phi_J and Z (mean and spread over the seeds), the kinetic/elastic ratio reached (the
# run's own error measure), the energy balance and the wall time: error against run time.
# Usage: bench/bench-dem-compress.sh [N] [MU] [SEEDS]     (Markdown on stdout)
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
N=${1:-128} MU=${2:-10} SEEDS=${3:-3}
PY=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for s in $(seq "$SEEDS"); do gen-hs -n "$N" --phi 0.45 --seed "$s" -o "$tmp/f$s.h5" 2>/dev/null; done
echo "### dem-compress: phi_J against the growth rate (N = $N, mu = $MU, zeta_n = 3, eta = 0.3, P = 1e-4, $SEEDS seeds; $(date -u +%F), $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg))"
echo
echo "| g | phi_J (mean +- sd over seeds) | Z | max kinetic/elastic | max energy balance | wall s (median) |"
echo "|---:|---|---|---:|---:|---:|"
for g in 1e-2 3e-3 1e-3 3e-4 1e-4; do
  for s in $(seq "$SEEDS"); do
    dem-compress --mu "$MU" --zeta-n 3 --eta 0.3 --growth-rate "$g" "$tmp/f$s.h5" -o "$tmp/i.h5" 2>&1 >/dev/null | tail -n 1
  done | $PY -c "
import json, statistics, sys
r = [json.loads(l) for l in sys.stdin if l.startswith('{')]
p = [x['work']['phi_j'] for x in r]; z = [x['work']['contact_number'] for x in r]
sd = lambda v: statistics.stdev(v) if len(v) > 1 else 0.0
print('| $g | %.4f +- %.4f | %.2f +- %.2f | %.1e | %.1e | %.1f |' % (statistics.mean(p), sd(p), statistics.mean(z), sd(z),
      max(x['error']['kinetic_ratio'] for x in r), max(x['error']['energy_balance'] for x in r),
      statistics.median(x['wall_s'] for x in r)))"
done
