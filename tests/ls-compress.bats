#!/usr/bin/env bats
# ls-compress: Lubachevsky-Stillinger jamming from the command line. Jamming of a gen-hs
# fluid, pipes, soft-sphere input (--shrink-overlaps), a tilted box, zero-growth EDMD, and
# refusals. Overlaps are checked by brute force in numpy, outside our code.
bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export D="$BATS_FILE_TMPDIR"
  # Long enough MC equilibration that no memory of the start lattice is left (N = 256).
  gen-hs -n 256 --phi 0.45 --equil-sweeps 1000 --sweeps 0 --seed 5 -o "$D/fluid.h5" 2>/dev/null
}
setup() { load helpers; cd "$BATS_TEST_TMPDIR"; }

# Smallest pair distance over contact distance, brute force over 27 images, any tilt.
min_ratio_py() {
  $PY - "$1" <<'PY'
import h5py, numpy as np, sys
f = h5py.File(sys.argv[1])
x = f["particles/trajectory/position/value"][-1]; H = f["particles/trajectory/box/edges/value"][-1].T
dia = f["particles/trajectory/diameter"][:]
s = x @ np.linalg.inv(H).T
d = s[:, None, :] - s[None, :, :]
d -= np.round(d)
sig = 0.5 * (dia[:, None] + dia[None, :])
best = np.inf
for i in (-1, 0, 1):
    for j in (-1, 0, 1):
        for k in (-1, 0, 1):
            r = np.linalg.norm((d + [i, j, k]) @ H.T, axis=-1) / sig
            np.fill_diagonal(r, np.inf)
            best = min(best, r.min())
print(repr(best))
PY
}

@test "jams a gen-hs fluid near random close packing, no overlaps, contacts with gaps" {
  run -0 --separate-stderr t ls-compress --rate 0.01 "$D/fluid.h5" -o jammed.h5 --trace trace.csv
  [[ $(summary_field 'd["work"]["stop_reason"]') == pressure ]]
  run -0 summary_field '0.62 < d["work"]["phi"] < 0.65 and d["error"]["reduced_pressure"] > 1e12'
  assert_output True
  run -0 summary_field 'd["work"]["state"] != "crystallised" and d["work"]["contacts"]["q6"] < 0.2'
  assert_output True
  run -0 summary_field '5.0 < d["work"]["contacts"]["table1"]["z_non_rattler"] < 6.1'
  assert_output True
  r=$(min_ratio_py jammed.h5)
  $PY -c "assert $r >= 1.0, $r"
  run -0 $PY -c "
import h5py, numpy as np
f = h5py.File('jammed.h5')
gap = f['connectivity/contact_data/gap'][:]; pairs = f['connectivity/contacts'][:]
dia = f['particles/trajectory/diameter'][:]
print(len(gap) == len(pairs) > 256, gap.min() >= 0, gap.max() < 1e-9 * dia.mean() * (1 + 1e-6),
      np.ptp(dia) == 0, 'reduced_pressure' in f['series'])"
  assert_output "True True True True True"
  head -n 1 trace.csv | grep -q '^cycle,collisions,time,wall_s,phi,reduced_pressure,relative_growth$'
  [[ $(wc -l < trace.csv) -gt 10 ]]
}

@test "reads and writes pipes, xyz too" {
  run -0 --separate-stderr bash -c "gen-hs -n 100 --phi 0.3 --equil-sweeps 50 --sweeps 0 --format xyz \
    | ls-compress --rate 0.1 - | ls-compress --rate 0.1 --format xyz - > out.xyz"
  run -0 $PY -c "import ase.io; a = ase.io.read('out.xyz'); print(len(a))"
  assert_output 100
}

@test "--shrink-overlaps: soft-sphere input with overlaps of 1e-9 is shrunk, then jammed in place" {
  ls-compress --rate 0.1 "$D/fluid.h5" -o j.h5 2>/dev/null
  # Inflate the diameters by 2e-9: every near contact now overlaps, as in an AQS state.
  $PY -c "
import h5py
f = h5py.File('j.h5', 'r+'); f['particles/trajectory/diameter'][:] *= 1 + 2e-9"
  run -65 --separate-stderr t ls-compress --rate 0.1 j.h5 -o no.h5
  assert_one_line_error ls-compress "overlap"
  assert_no_output no.h5
  run -0 --separate-stderr t ls-compress --shrink-overlaps --rate 0.1 j.h5 -o again.h5
  run -0 summary_field '1e-9 < d["work"]["input_shrink"] < 1e-8 and d["work"]["max_displacement"] < 1e-6'
  assert_output True
  r=$(min_ratio_py again.h5)
  $PY -c "assert $r >= 1.0, $r"
}

@test "a tilted (sheared) box: tilt kept, jammed, no overlaps" {
  # Random insertion of 128 unit spheres at phi = 0.3 in a box with xz = 0.4 L (numpy).
  $PY - <<'PY'
import numpy as np
rng = np.random.default_rng(3); n = 128; L = (n * np.pi / 6 / 0.3) ** (1 / 3)
H = np.array([[L, 0, 0.4 * L], [0, L, 0], [0, 0, L]])  # columns are box vectors
imgs = np.array([[i, j, k] for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)])
pts = np.zeros((0, 3))
while len(pts) < n:
    r = H @ rng.random(3)
    s = np.linalg.solve(H, (pts - r).T).T
    s -= np.round(s)
    if len(pts) and np.linalg.norm((s[:, None, :] + imgs[None]) @ H.T, axis=-1).min() <= 1:
        continue
    pts = np.vstack([pts, r])
with open('tilted.xyz', 'w') as f:
    f.write(f"{n}\nLattice=\"{L} 0 0 0 {L} 0 {0.4 * L} 0 {L}\" Properties=species:S:1:pos:R:3:radius:R:1\n")
    for p in pts: f.write(f"X {p[0]:.17g} {p[1]:.17g} {p[2]:.17g} 0.5\n")
PY
  run -0 --separate-stderr t ls-compress --rate 0.02 tilted.xyz -o tj.h5
  run -0 summary_field '0.58 < d["work"]["phi"] < 0.655 and d["work"]["stop_reason"] == "pressure"'
  assert_output True
  run -0 $PY -c "
import h5py; e = h5py.File('tj.h5')['particles/trajectory/box/edges/value'][-1]
print(abs(e[2][0] - 0.4 * e[0][0]) < 1e-12 * e[0][0])"
  assert_output True
  r=$(min_ratio_py tj.h5)
  $PY -c "assert $r >= 1.0, $r"
}

@test "--rate 0: hard-sphere EDMD, v_rms = 1, pressure with an error bar, unit diameters" {
  run -0 --separate-stderr t ls-compress --rate 0 --cycles 300 --equil-cycles 30 --velocities --unit-diameter \
    "$D/fluid.h5" -o md.h5
  run -0 summary_field 'abs(d["error"]["reduced_pressure_mean"] - 9.3847) < 4 * d["error"]["reduced_pressure_error"] + 0.05'
  assert_output True
  run -0 $PY -c "
import h5py, numpy as np
f = h5py.File('md.h5'); v = f['particles/trajectory/velocity/value'][-1]
print(abs((v ** 2).sum(1).mean() - 1) < 1e-9, np.allclose(f['particles/trajectory/diameter'][:], 1, rtol=1e-14))"
  assert_output "True True"
}

@test "refuses bad requests with one line" {
  run -2 --separate-stderr ls-compress --rate -1 "$D/fluid.h5" -o o.h5;       assert_one_line_error ls-compress "--rate"
  run -2 --separate-stderr ls-compress --rate 0 "$D/fluid.h5" -o o.h5;        assert_one_line_error ls-compress "--cycles"
  run -2 --separate-stderr ls-compress --phi 0.40 "$D/fluid.h5" -o o.h5;      assert_one_line_error ls-compress "only compresses"
  run -2 --separate-stderr ls-compress --rate-unit furlongs "$D/fluid.h5" -o o.h5; assert_one_line_error ls-compress "--rate-unit"
  run -2 --separate-stderr ls-compress --rate abc "$D/fluid.h5" -o o.h5;      assert_one_line_error ls-compress "not a finite number"
  assert_no_output o.h5
}

@test "--phi stops exactly at a target density" {
  run -0 --separate-stderr t ls-compress --rate 0.01 --phi 0.55 "$D/fluid.h5" -o p.h5
  run -0 summary_field 'd["work"]["stop_reason"] == "phi-target" and abs(d["work"]["phi"] - 0.55) < 1e-9'
  assert_output True
}

@test "every diverged state carries a rigidity verdict, and the rescale schedule is recorded" {
  for sch in cycle heating; do
    run -0 --separate-stderr t ls-compress --rate 0.1 --rescale $sch "$D/fluid.h5" -o r.h5
    run -0 summary_field '(lambda w, r: (w["rescale"], r["eps"], r["verdict"] == ("jammed" if r["pressure"] > 1e-3 * r["eps"] else "unjammed"), w["state"] == {"jammed": "jammed", "unjammed": "arrested"}[r["verdict"]], r["residual"] <= 1e-13))(d["work"], d["work"]["rigidity"])'
    assert_output "('$sch', 0.0001, True, True, True)"
  done
  # --phi stops before divergence: no test, a fluid.
  run -0 --separate-stderr t ls-compress --rate 0.1 --phi 0.5 "$D/fluid.h5" -o p.h5
  run -0 summary_field '(d["work"]["rigidity"], d["work"]["state"])'
  assert_output "(None, 'fluid')"
  run -2 --separate-stderr ls-compress --rescale sometimes "$D/fluid.h5" -o o.h5; assert_one_line_error ls-compress "--rescale"
  run -2 --separate-stderr ls-compress --rigidity-eps 0.5 "$D/fluid.h5" -o o.h5; assert_one_line_error ls-compress "--rigidity-eps"
}

@test "issue 30.2: no success without the physics: infinite pressure, --phi not reached, an arrest below freezing" {
  gen-hs -n 256 --phi 0.3 --seed 1 -o v.h5 2>/dev/null  # equilibrated and sampled: no lattice memory left
  # g >= 1: refused before any work (g = 1000 hung before).
  for g in 1 10 1000; do
    run -2 --separate-stderr timeout 10 ls-compress --rate $g v.h5 -o o.h5
    assert_one_line_error ls-compress "--rate $g grows the spheres faster than they move"
  done
  # g = 0.5 arrests below the freezing density 0.494 (measured 0.42; 0.48 at g = 0.3): refused, or kept on request.
  # (stderr: the run's log line, its summary with status "refused", then the error line)
  run -1 --separate-stderr t ls-compress --rate 0.5 v.h5 -o o.h5
  [[ ${stderr##*$'\n'} == "ls-compress: error: the pressure diverged after "*" below the hard-sphere freezing density 0.494"*"(nothing written)" ]]
  [[ $stderr == *'"status":"refused"'* ]]
  assert_no_output o.h5
  run -0 --separate-stderr t ls-compress --rate 0.5 --accept-arrest v.h5 -o o.h5
  $PY -c "import sys; phi = float(sys.argv[1]); assert phi < 0.494, phi" "$(summary_field "d['work']['phi']")"
  # A density beyond jamming is not reached: exit 1, nothing written (it exited 0 at 0.636).
  run -1 --separate-stderr t ls-compress --rate 0.01 --phi 0.70 v.h5 -o p.h5
  [[ ${stderr##*$'\n'} == "ls-compress: error: --phi 0.7 was not reached: the run stopped on pressure"* ]]
  assert_no_output p.h5
}
