#!/usr/bin/env bash
# gen-hs benchmark: (1) MC sweep rate for N = 2000 at phi = 0.45 (median of 3, from the
# difference of two run lengths, so start-up and I/O cancel); (2) the error of the
# equation of state against run time: production sweeps K -> reduced pressure, its block
# standard error, the deviation from Carnahan-Starling (9.3847), wall seconds.
# Usage: bench/bench-gen-hs.sh [N]     (prints a Markdown table on stdout)
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
N=${1:-2000}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
wall() { "$@" 2>&1 >/dev/null | tail -n 1 | /usr/bin/python3 -c "import json,sys; print(json.loads(sys.stdin.read())['wall_s'])"; }

echo "# gen-hs benchmark, $(date -u +%F), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo
echo "## MC sweep rate, N = $N, phi = 0.45 (no sampling)"
rates=()
for rep in 1 2 3; do
  a=$(wall gen-hs -n "$N" --phi 0.45 --equil-sweeps 200 --sweeps 0 --seed $rep -o "$tmp/a.h5")
  b=$(wall gen-hs -n "$N" --phi 0.45 --equil-sweeps 1200 --sweeps 0 --seed $rep -o "$tmp/b.h5")
  rates+=("$(/usr/bin/python3 -c "print(1000/($b-$a))")")
done
/usr/bin/python3 - "$N" "${rates[@]}" <<'PY'
import sys, statistics
n = int(sys.argv[1]); r = sorted(map(float, sys.argv[2:]))
m = statistics.median(r)
print(f"sweeps/s: median {m:.0f} (runs: {', '.join(f'{x:.0f}' for x in r)}); "
      f"{1e9 / (m * n):.0f} ns per attempted move")
PY
echo
echo "## Pressure error against run time, N = $N, phi = 0.45 (seed 1; sampling every sweep)"
echo
echo "| production sweeps | P/(rho kT) | block std. error | P - CS | wall s |"
echo "|---:|---:|---:|---:|---:|"
for k in 250 500 1000 2000 4000; do
  gen-hs -n "$N" --phi 0.45 --equil-sweeps 500 --sweeps $k --seed 1 -o "$tmp/p.h5" 2> "$tmp/err"
  tail -n 1 "$tmp/err" | /usr/bin/python3 -c "
import json,sys; d=json.loads(sys.stdin.read()); e=d['error']
print(f\"| $k | {e['reduced_pressure']:.4f} | {e['reduced_pressure_error']:.4f} | {e['reduced_pressure']-e['carnahan_starling']:+.4f} | {d['wall_s']:.2f} |\")"
done
echo
echo "## Dense starts, N = $N, default route (MC at 0.45, event-driven compression, EDMD relaxation, 1000 MC sweeps)"
echo
echo "| phi | wall s | user s | P (MC contact value) | blocking / naive error | discarded | P (EDMD virial) | CS | (P_MC - CS) / err | msd (D^2) | coll./sphere | Q6 |"
echo "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for phi in 0.45 0.50 0.54 0.58; do
  /usr/bin/time -f %U -o "$tmp/user" gen-hs -n "$N" --phi $phi --seed 1 -o "$tmp/d.h5" 2> "$tmp/err"
  tail -n 1 "$tmp/err" | /usr/bin/python3 -c "
import json,sys; d=json.loads(sys.stdin.read()); e=d['error']; w=d['work']; m=w['md'] or {}; em=e.get('md') or {}
f=lambda x: 'n/a' if x is None else f'{x:.3f}'
print(f\"| $phi | {d['wall_s']:.1f} | {open('$tmp/user').read().strip()} | {e['reduced_pressure']:.3f} +- {e['reduced_pressure_error']:.3f} | {e['reduced_pressure_error']/e['naive_error']:.1f} | {e['discarded']} | {f(em.get('reduced_pressure'))} +- {f(em.get('reduced_pressure_error'))} | {e['carnahan_starling']:.3f} | {(e['reduced_pressure']-e['carnahan_starling'])/e['reduced_pressure_error']:+.1f} | {f(m.get('msd'))} | {m.get('relax_collisions', 0)/$N:.0f} | {w['q6']:.3f} |\")"
done
