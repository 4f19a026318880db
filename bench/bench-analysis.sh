#!/usr/bin/env bash
# Structure-analysis benchmark (issue 5): wall time per configuration of gofr, fabric and
# percolate on N = 2000 (target: under 50 ms each). Each tool runs on 1 and on K + 1 copies
# of the same file; the difference over K is the cost per configuration, start-up cancels.
# File reading is included (an upper bound on the analysis cost).
# Usage: bench/bench-analysis.sh [N] [K]     (prints a Markdown table on stdout)
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
N=${1:-2000}
K=${2:-40}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
wall() { "$@" 2>&1 >/dev/null | tail -n 1 | /usr/bin/python3 -c "import json,sys; print(json.loads(sys.stdin.read())['wall_s'])"; }

# A fluid at phi = 0.45 (gen-hs --phi 0.55 currently fails with 'box rescale created an
# overlap'); contacts within tol = 0.01 give Z ~ 0.5, many small clusters.
gen-hs -n "$N" --phi 0.45 --equil-sweeps 100 --sweeps 0 --seed 1 -o "$tmp/c.h5" 2>/dev/null
many=()
for k in $(seq 0 "$K"); do ln -s "$tmp/c.h5" "$tmp/c$k.h5"; many+=("$tmp/c$k.h5"); done

per_config() {  # command with @ where the inputs go; prints milliseconds per configuration
  local one=() all=() w a b
  for w in "$@"; do
    if [[ $w == @ ]]; then one+=("$tmp/c0.h5"); all+=("${many[@]}"); else one+=("$w"); all+=("$w"); fi
  done
  a=$(wall "${one[@]}")
  b=$(wall "${all[@]}")
  /usr/bin/python3 -c "print(f'{1000 * ($b - $a) / $K:.1f}')"
}

echo "# Analysis benchmark, $(date -u +%F), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo
echo "N = $N, phi = 0.45 (gen-hs fluid), $K configurations per run, one core."
echo
echo "| command | ms per configuration |"
echo "|---|---:|"
# Word splitting of the command is intended: @ is replaced by the file list.
for cmd in "gofr @ -o /dev/null" "gofr --log-bins --contact-value @ -o /dev/null" \
           "fabric --tol 0.01 @ -o /dev/null" "fabric --tol 0.01 --rattlers table1 @ -o /dev/null" \
           "percolate --tol 0.01 @ -o /dev/null" "percolate --tol 0.01 --rule stable4 @ -o /dev/null"; do
  read -r -a words <<< "$cmd"
  echo "| \`$cmd\` | $(per_config "${words[@]}") |"
done
