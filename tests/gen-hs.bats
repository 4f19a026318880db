#!/usr/bin/env bats
# gen-hs physics and refusals: Carnahan-Starling, no overlaps, exact rescaling, limits.
bats_require_minimum_version 1.5.0
setup() { load helpers; cd "$BATS_TEST_TMPDIR"; }

# Smallest pair distance over diameter, brute force in numpy (an independent check).
min_ratio_py() {
  $PY - "$1" <<'PY'
import h5py, numpy as np, sys
f = h5py.File(sys.argv[1])
x = f["particles/trajectory/position/value"][-1]; H = f["particles/trajectory/box/edges/value"][-1].T
s = x @ np.linalg.inv(H).T
d = s[:, None, :] - s[None, :, :]
d -= np.round(d)
best = np.inf
for i in (-1, 0, 1):
    for j in (-1, 0, 1):
        for k in (-1, 0, 1):
            r = np.linalg.norm((d + [i, j, k]) @ H.T, axis=-1)
            np.fill_diagonal(r, np.inf)
            best = min(best, r.min())
print(best)
PY
}

@test "pressure at phi = 0.45 agrees with Carnahan-Starling (9.3847) within its error bar" {
  run -0 --separate-stderr t gen-hs -n 500 --phi 0.45 --equil-sweeps 500 --sweeps 3000 --seed 11 -o fluid.h5
  p=$(summary_field 'd["error"]["reduced_pressure"]')
  e=$(summary_field 'd["error"]["reduced_pressure_error"]')
  run -0 $PY -c "p,e=$p,$e; cs=9.384673; print(abs(p-cs) < 3*e, e < 0.1)"
  assert_output "True True"
}

@test "issue 12: a compressed fluid's pressure is not biased by the relaxation, and its error is not naive" {
  # N = 300 at 0.50 by event-driven compression: seeds 1-4 against Carnahan-Starling (13.0).
  # Before: seed 1 gave 13.83 +- 0.10 (8 errors) from MC compression and block errors.
  for s in 1 2 3 4; do
    run -0 --separate-stderr t gen-hs -n 300 --phi 0.50 --seed $s -o f$s.h5
    printf '%s\n' "$stderr" | tail -n 1 >> summaries
  done
  run -0 $PY - <<'PY'
import json, math
cs = 13.0
ds = [json.loads(l) for l in open("summaries")]
z = []
for d in ds:
    e, w = d["error"], d["work"]
    z.append((e["reduced_pressure"] - cs) / e["reduced_pressure_error"])
    # MC samples one sweep apart are correlated: the blocking error exceeds the naive one.
    assert e["reduced_pressure_error"] > 1.3 * e["naive_error"], e
    # EDMD's collision virial on the same run agrees with the MC contact value.
    m = e["md"]
    assert abs(m["reduced_pressure"] - e["reduced_pressure"]) < 4 * math.hypot(m["reduced_pressure_error"], e["reduced_pressure_error"]), e
    assert w["md"]["msd_reached"] and w["q6"] < 0.1 and abs(w["phi"] - 0.5) < 1e-12, w
assert all(abs(x) < 3 for x in z), z
assert abs(sum(z)) / math.sqrt(len(z)) < 3, z  # on average within 3 errors
print("ok")
PY
  assert_output ok
}

@test "no overlaps, at low and high density, checked by brute force outside our code" {
  for phi in 0.05 0.26 0.58; do
    gen-hs -n 150 --phi $phi --equil-sweeps 50 --sweeps 20 --seed 4 -o f$phi.h5 2>/dev/null
    r=$(min_ratio_py f$phi.h5)
    $PY -c "assert $r >= 1.0, $r"
  done
}

@test "--from rescales exactly and refuses any rescale that would overlap" {
  gen-hs -n 100 --phi 0.50 --equil-sweeps 50 --sweeps 10 --seed 2 -o dense.h5 2>/dev/null
  run -0 --separate-stderr gen-hs --from dense.h5 --phi 0.26 -o dilute.h5
  run -0 $PY -c "
import h5py, numpy as np
a, b = h5py.File('dense.h5'), h5py.File('dilute.h5')
xa, xb = a['particles/trajectory/position/value'][-1], b['particles/trajectory/position/value'][-1]
ea, eb = a['particles/trajectory/box/edges/value'][-1], b['particles/trajectory/box/edges/value'][-1]
s = (0.50 / 0.26) ** (1 / 3)
print(np.allclose(xb, xa * s, rtol=1e-14, atol=1e-13), np.allclose(eb, ea * s, rtol=1e-14))"
  assert_output "True True"
  run -1 --separate-stderr gen-hs --from dilute.h5 --phi 0.55 -o no.h5
  assert_one_line_error gen-hs "would create overlaps"
  assert_no_output no.h5
}

@test "overlapping hard spheres are refused as input" {
  printf '2\nLattice="4 0 0 0 4 0 0 0 4" Properties=species:S:1:pos:R:3\nX 1 1 1\nX 1.5 1 1\n' > overlap.xyz
  run -65 --separate-stderr gen-hs --from overlap.xyz --phi 0.01 -o out.h5
  assert_one_line_error gen-hs "overlap"
  assert_no_output out.h5
}

@test "impossible or unreachable requests are refused with a clear message" {
  run -2 --separate-stderr gen-hs -n 0 --phi 0.3 -o o.h5;      assert_one_line_error gen-hs "positive integer"
  run -2 --separate-stderr gen-hs -n -4 --phi 0.3 -o o.h5;     assert_one_line_error gen-hs "positive integer"
  run -2 --separate-stderr gen-hs -n 10 --phi 0 -o o.h5;       assert_one_line_error gen-hs "positive"
  run -2 --separate-stderr gen-hs -n 10 --phi -0.2 -o o.h5;    assert_one_line_error gen-hs "positive"
  run -2 --separate-stderr gen-hs -n 10 --phi 0.70 -o o.h5;    assert_one_line_error gen-hs "random close packing"
  run -2 --separate-stderr gen-hs -n 10 --phi abc -o o.h5;     assert_one_line_error gen-hs "not a finite number"
  run -2 --separate-stderr gen-hs -n 10 -o o.h5;               assert_one_line_error gen-hs "--phi is required"
  run -1 --separate-stderr gen-hs -n 10 --phi 0.62 -o o.h5;    assert_one_line_error gen-hs "gen-hs --from"
  run -1 --separate-stderr gen-hs -n 300 --phi 0.59 --compress-method mc --equil-sweeps 0 --max-compress-sweeps 3 -o o.h5
  assert_one_line_error gen-hs "stalled"
  assert_no_output o.h5
  run -1 --separate-stderr gen-hs -n 300 --phi 0.60 --md-rate 0.1 --equil-sweeps 0 -o o.h5
  assert_one_line_error gen-hs "jammed at phi"
  assert_no_output o.h5
  run -2 --separate-stderr gen-hs -n 10 --phi 0.3 --compress-method lots -o o.h5; assert_one_line_error gen-hs "--compress"
}

@test "HDF5 is never written to a terminal" {
  command -v script >/dev/null || skip "script(1) not available"
  run script -qec "gen-hs -n 10 --phi 0.1 --equil-sweeps 1 --sweeps 1" /dev/null
  [[ $status -eq 2 ]]
  assert_output --partial "refusing to write binary HDF5 to a terminal"
}
