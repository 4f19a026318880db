#!/usr/bin/env bash
# ls-compress benchmark: (1) N = 2000 from an MC fluid at phi = 0.45 to reduced pressure
# 1e12 at g = 0.1, 0.01, 0.001 (median of REPS runs with different velocity seeds):
# collisions, wall time, collisions/s, phi_J, rattlers and Z; (2) the error against run
# time: distance from jamming (pressure, relative growth per cycle, phi_J - phi) against
# wall seconds along one g = 0.01 run; (3) cost against N at g = 0.01 (must be linear:
# collisions per N and collisions per second flat).
# Usage: bench/bench-ls-compress.sh      (REPS=3, NMAX=32000 by default; Markdown on stdout)
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
REPS=${REPS:-3}
NMAX=${NMAX:-32000}
PY=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
summary() { tail -n 1 "$1"; }

echo "# ls-compress benchmark, $(date -u +%F), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo
gen-hs -n 2000 --phi 0.45 --equil-sweeps 1000 --sweeps 0 --seed 1 -o "$tmp/f2000.h5" 2>/dev/null

echo "## N = 2000 from phi = 0.45 to P/(rho kT) = 1e12 (median of runs; velocity seeds 1..$REPS)"
echo
echo "| g | runs | collisions | wall s | collisions/s | phi_J (runs) | rattlers (table1) | Z_nr (table1) | iterative backbone | state |"
echo "|---:|---:|---:|---:|---:|---|---:|---:|---:|---|"
for g in 0.1 0.01 0.001; do
  reps=$REPS; [[ $g == 0.001 ]] && reps=$(( REPS < 2 ? REPS : 2 ))
  for s in $(seq 1 "$reps"); do
    ls-compress --rate "$g" --seed "$s" "$tmp/f2000.h5" -o "$tmp/j.h5" 2> "$tmp/err.$g.$s"
    summary "$tmp/err.$g.$s" >> "$tmp/runs.$g"
  done
  $PY - "$g" "$tmp/runs.$g" <<'PY'
import json, statistics as st, sys
g, path = sys.argv[1], sys.argv[2]
runs = [json.loads(l) for l in open(path)]
w = [r["work"] for r in runs]
med = lambda k: st.median(x[k] for x in w)
c1 = lambda k: st.median(x["contacts"]["table1"][k] for x in w)
bb = [x["contacts"]["iterative"]["rattler_fraction"] for x in w]
print(f"| {g} | {len(w)} | {med('collisions'):.3g} | {st.median(r['wall_s'] for r in runs):.2f} | "
      f"{med('collisions_per_s') / 1e6:.2f} M | {', '.join(f'{x[chr(112)+chr(104)+chr(105)]:.4f}' for x in w)} | "
      f"{c1('rattler_fraction'):.3f} | {c1('z_non_rattler'):.3f} | "
      f"{'empty' if min(bb) == 1 else f'{1 - min(bb):.2f} of spheres'} | {', '.join(sorted(set(x['state'] for x in w)))} |")
PY
done
echo
echo "Contacts: gap < 1e-9 <D>. table1: rattlers Z <= 3, Z_nr their mean Z (the paper's Table I);"
echo "iterative backbone: what survives removing spheres with < 4 contacts or all in a half space."
echo

echo "## Error against run time: one run, g = 0.01, seed 1 (trace)"
echo
ls-compress --rate 0.01 --seed 1 "$tmp/f2000.h5" -o "$tmp/j.h5" --trace "$tmp/trace.csv" 2>/dev/null
$PY - "$tmp/trace.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
phi_j = float(rows[-1]["phi"])
print("| P/(rho kT) reached | wall s | collisions | phi | phi_J - phi | relative growth per cycle |")
print("|---:|---:|---:|---:|---:|---:|")
for p in [1e1, 1e2, 1e3, 1e4, 1e6, 1e8, 1e10, 1e12]:
    for r in rows:
        if float(r["reduced_pressure"]) >= p:
            print(f"| {p:.0e} | {float(r['wall_s']):.3f} | {int(r['collisions'])} | {float(r['phi']):.10f} | "
                  f"{phi_j - float(r['phi']):.2e} | {float(r['relative_growth']):.2e} |")
            break
PY
echo

echo "## Cost against N, g = 0.01, to P = 1e12 (one run each; fluids by gen-hs, 300 sweeps)"
echo
echo "| N | collisions | collisions / N | wall s | collisions/s | phi_J |"
echo "|---:|---:|---:|---:|---:|---:|"
for n in 256 1000 2000 4000 8000 16000 32000; do
  (( n > NMAX )) && continue
  gen-hs -n "$n" --phi 0.45 --equil-sweeps 300 --sweeps 0 --seed 2 -o "$tmp/fn.h5" 2>/dev/null
  ls-compress --rate 0.01 "$tmp/fn.h5" -o "$tmp/jn.h5" 2> "$tmp/errn"
  summary "$tmp/errn" | $PY -c "
import json, sys; d = json.loads(sys.stdin.read()); w = d['work']
print(f\"| $n | {w['collisions']} | {w['collisions'] / $n:.0f} | {d['wall_s']:.2f} | {w['collisions_per_s'] / 1e6:.2f} M | {w['phi']:.4f} |\")"
done
