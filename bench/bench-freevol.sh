#!/usr/bin/env bash
# freevol benchmark (issue 6): all exact free volumes of N = 2000 near jamming (a gen-hs
# state at phi = 0.58; target under 2 s on one core, after the file read), cost against N
# (the same state tiled 1, 2, 4, 8 times: equal local structure, so the cost per sphere
# must stay flat), and the exact method against a grid flood fill of the same cavities
# (error against run time).
# Usage: bench/bench-freevol.sh [RUNS]      (prints a Markdown report on stdout)
# The phi = 0.58 state takes ~4 min of MC to make; it is cached in results/bench-cache/.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
RUNS=${1:-5}
PY=/usr/bin/python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cache=results/bench-cache
mkdir -p "$cache"
state=$cache/hs-n2000-phi058-seed1.h5
[[ -f $state ]] || gen-hs -n 2000 --phi 0.58 --equil-sweeps 100 --sweeps 0 --seed 1 -o "$state" 2>/dev/null

# Median over RUNS of the free-volume computation time (work.compute_s, file read excluded).
median_compute() {
  local f=$1 k out=()
  for k in $(seq "$RUNS"); do
    out+=("$(freevol --check 0 "$f" -o /dev/null 2>&1 >/dev/null | tail -n 1 |
             $PY -c "import json,sys; print(json.loads(sys.stdin.read())['work']['compute_s'])")")
  done
  printf '%s\n' "${out[@]}" | $PY -c "import sys, statistics; v=[float(x) for x in sys.stdin]; print(f'{statistics.median(v):.3f} {min(v):.3f} {max(v):.3f}')"
}

# Tile the state nx x ny x nz times (h5py).
tile() {
  $PY - "$state" "$2" "$1" <<'PY'
import h5py, numpy as np, shutil, sys
src, dst, reps = sys.argv[1], sys.argv[2], [int(c) for c in sys.argv[3]]
a = h5py.File(src)
x = a["particles/trajectory/position/value"][-1]; E = a["particles/trajectory/box/edges/value"][-1]; d = a["particles/trajectory/diameter"][()]
xs = [x + i * E[0] + j * E[1] + k * E[2] for i in range(reps[0]) for j in range(reps[1]) for k in range(reps[2])]
X = np.concatenate(xs); E2 = E * np.array(reps)[:, None]
with open(dst + ".xyz", "w") as f:
    f.write(f"{len(X)}\nLattice=\"{' '.join(repr(float(v)) for v in E2.ravel())}\" Properties=species:S:1:pos:R:3:radius:R:1\n")
    r = np.tile(d, len(xs)) / 2
    for p, rr in zip(X, r): f.write(f"X {p[0]!r} {p[1]!r} {p[2]!r} {rr!r}\n")
PY
  sj-convert "$2.xyz" -o "$2" 2>/dev/null
}

echo "# freevol benchmark, $(date -u +%F), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo
echo "State: gen-hs N = 2000 at phi = 0.58 (seed 1, MC compression; no jammed packing yet)."
echo "Times: work.compute_s of \`freevol --check 0\` (every free volume and surface, file read"
echo "excluded), median (min, max) of $RUNS runs, one core."
echo
echo "| N | tiling | compute s (median) | min | max | us per sphere | closed | cells per cavity |"
echo "|---:|---|---:|---:|---:|---:|---:|---:|"
for t in 111 211 221 222; do
  f=$tmp/t$t.h5
  if [[ $t == 111 ]]; then cp "$state" "$f"; else tile "$t" "$f"; fi
  n=$((2000 * ${t:0:1} * ${t:1:1} * ${t:2:1}))
  read -r med lo hi <<< "$(median_compute "$f")"
  stats=$(freevol --check 0 "$f" -o /dev/null 2>&1 >/dev/null | tail -n 1 |
          $PY -c "import json,sys; w=json.loads(sys.stdin.read())['work']; print(w['closed'], round(w['cells_per_cavity'], 2))")
  echo "| $n | ${t:0:1}x${t:1:1}x${t:2:1} | $med | $lo | $hi | $($PY -c "print(f'{1e6 * $med / $n:.0f}')") | ${stats% *} | ${stats#* } |"
done
echo

# Exact against grid flood fill on the same cavities: a small C++ driver over the library.
cat > "$tmp/grid.cpp" <<'CPP'
// Exact free volumes against a 6-connected grid flood fill of spacing h = v^(1/3)/k.
#include "free_volume.hpp"
#include "neighbors.hpp"
#include "particle_io.hpp"
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
using namespace sj;
using Clock = std::chrono::steady_clock;
static double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
struct Sphere { Vec3 r; double s; };
static double flood(const std::vector<Sphere>& nb, double half, double h) {
  for (int attempt = 0; attempt < 4; ++attempt, half *= 2) {
    const int m = (int)std::ceil(half / h), side = 2 * m + 1;
    std::vector<char> st((size_t)side * side * side, 0);
    auto idx = [&](int a, int b, int c) { return ((size_t)(a + m) * side + (b + m)) * side + (c + m); };
    std::deque<std::array<int, 3>> q{{0, 0, 0}};
    st[idx(0, 0, 0)] = 1;
    long count = 1;
    bool leaked = false;
    const int step[6][3] = {{1,0,0},{-1,0,0},{0,1,0},{0,-1,0},{0,0,1},{0,0,-1}};
    while (!q.empty() && !leaked) {
      auto p = q.front(); q.pop_front();
      for (auto& d : step) {
        int a = p[0] + d[0], b = p[1] + d[1], c = p[2] + d[2];
        if (std::abs(a) > m || std::abs(b) > m || std::abs(c) > m) { leaked = true; break; }
        char& s = st[idx(a, b, c)];
        if (s) continue;
        const Vec3 x(a * h, b * h, c * h);
        bool free = true;
        for (const Sphere& sp : nb) if ((x - sp.r).squaredNorm() < sp.s * sp.s) { free = false; break; }
        s = free ? 1 : 2;
        if (free) ++count, q.push_back({a, b, c});
      }
    }
    if (!leaked) return count * h * h * h;
  }
  return -1;
}
int main(int argc, char** argv) {
  const ParticleData d = read_particles(argv[1]);
  const Frame& f = d.last();
  const int samples = std::atoi(argv[2]);
  FreeVolumeCalculator calc(f.box, f.position, d.diameter, {});
  CellGrid grid(f.box, 2.5);
  grid.assign(f.position);
  std::vector<int> ids;
  for (int k = 0; k < samples; ++k) ids.push_back((int)((long)k * 7919 % (long)d.size()));
  std::vector<double> exact;
  auto t0 = Clock::now();
  for (int i : ids) exact.push_back(calc.cavity(i).volume);
  const double t_exact = seconds(t0) / samples;
  std::printf("| exact (this library) | rounding (s_f check above) | %.0f |\n", 1e6 * t_exact);
  for (int k : {4, 8, 16, 32, 64}) {
    std::vector<double> err;
    double t = 0;
    for (size_t n = 0; n < ids.size(); ++n) {
      std::vector<Sphere> nb;
      grid.for_each_near(f.position[(size_t)ids[n]], ids[n], [&](int, const Vec3& r, double) { nb.push_back({r, 1.0}); });
      const double size = std::cbrt(exact[n]);
      auto t1 = Clock::now();
      const double v = flood(nb, size, size / k);
      t += seconds(t1);
      err.push_back(std::abs(v / exact[n] - 1));
    }
    std::sort(err.begin(), err.end());
    std::printf("| grid, h = v^(1/3)/%d | %.1e | %.0f |\n", k, err[err.size() / 2], 1e6 * t / samples);
  }
}
CPP
g++ -std=c++17 -O2 -DNDEBUG -Ilib -isystem /usr/include/eigen3 -isystem /usr/include/hdf5/serial "$tmp/grid.cpp" \
  build/libshearjam.a -L/usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5_hl -lhdf5 -o "$tmp/grid"
echo "Exact against a grid flood fill (6-connected nodes, spacing h = v^(1/3)/k per cavity, the"
echo "search cube placed by the exact answer, i.e. the grid is given its best case), 100 cavities"
echo "of the N = 2000 state. Exact error: s_f against -dv_f/dsigma, summary 'error.value'"
echo "$(freevol --check 64 "$state" -o /dev/null 2>&1 >/dev/null | tail -n 1 | $PY -c "import json,sys; e=json.loads(sys.stdin.read())['error']; print(f\"(max over {e['checked']} cavities: {e['value']:.1e})\")")."
echo
echo "| method | median relative error of v_f | us per cavity |"
echo "|---|---:|---:|"
"$tmp/grid" "$state" 100
echo

# Jammed packings (issue 12 item 10): the s_f check (error.value, --check 32) against the time
# of all free volumes (--check 0), LS packings at reduced pressure 1e12 (cavities ~1e-12 sigma).
echo "LS-jammed packings (gen-hs phi = 0.45, 1000 sweeps, then \`ls-compress --rate 0.01\`, P ~ 1e12):"
echo "check = max |s_f + dv_f/dsigma| / s_f over 32 cavities, translation = max relative change of v_f"
echo "when the configuration is translated (error.translation); time = compute_s of --check 0, median of $RUNS."
echo
echo "| N | seed | P | check | translation | compute s | us per sphere |"
echo "|---:|---:|---:|---:|---:|---:|---:|"
for spec in "128 6" "256 5" "512 5"; do
  read -r n seed <<< "$spec"
  f=$tmp/j$n.h5
  gen-hs -n "$n" --phi 0.45 --equil-sweeps 1000 --sweeps 0 --seed "$seed" -o "$tmp/f$n.h5" 2>/dev/null
  p=$(ls-compress --rate 0.01 "$tmp/f$n.h5" -o "$f" 2>&1 | tail -n 1 |
      $PY -c "import json,sys; print(f\"{json.loads(sys.stdin.read())['error']['reduced_pressure']:.1e}\")")
  e=$(freevol --check 32 --accept-inaccurate "$f" -o /dev/null 2>&1 >/dev/null | tail -n 1 |
      $PY -c "import json,sys; e = json.loads(sys.stdin.read())['error']; print(f\"{e['value']:.1e} | {e['translation']:.1e}\")")
  read -r med lo hi <<< "$(median_compute "$f")"
  echo "| $n | $seed | $p | $e | $med | $($PY -c "print(f'{1e6 * $med / $n:.0f}')") |"
done
