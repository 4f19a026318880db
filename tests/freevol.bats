#!/usr/bin/env bats
# freevol: exact free volumes on gen-hs output: outputs (CSV, JSON, H5MD with per-particle
# scalars), pipes, sheared boxes and box flips, soft-sphere overlaps, refusals.

bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export D="$BATS_FILE_TMPDIR"
  gen-hs -n 256 --phi 0.5 --equil-sweeps 300 --sweeps 0 --seed 3 --reproducible -o "$D/hs.h5" 2>/dev/null
  gen-hs -n 256 --phi 0.5 --equil-sweeps 300 --sweeps 0 --seed 4 --reproducible -o "$D/hs2.h5" 2>/dev/null
}
setup() {
  load helpers
  cd "$BATS_TEST_TMPDIR"
}

@test "freevol: CSV distribution with a JSON summary; every cavity closed at phi = 0.5" {
  run -0 --separate-stderr t freevol "$D/hs.h5"
  assert_line "v_lo,v_hi,v,density,density_err"
  [ "$(summary_field "d['tool'], d['status'], d['work']['closed'], d['work']['open']")" = "freevol ok 256 0" ]
  # The error measure: s_f against -dv_f/dsigma on 8 cavities, to 1e-6.
  $PY -c "import sys; e = float(sys.argv[1]); assert 0 <= e < 1e-6, e" "$(summary_field "d['error']['value']")"
  [ "$(summary_field "d['error']['checked']")" = 8 ]
  # and v_f unchanged by a translation of the configuration to 1e-10 (rounding only).
  $PY -c "import sys; e = float(sys.argv[1]); assert 0 <= e < 1e-10, e" "$(summary_field "d['error']['translation']")"
  # 27 decades at 4 bins per decade.
  [ "$(printf '%s\n' "$output" | grep -c '^[0-9.e+-]*,')" -eq 108 ]
}

@test "freevol: per-particle free_volume and free_surface in the H5MD output, read back by h5py" {
  run -0 --separate-stderr t freevol "$D/hs.h5" -o out.h5
  $PY - <<'PY'
import h5py, numpy as np
f = h5py.File("out.h5")
v = f["particles/trajectory/free_volume/value"][-1]; s = f["particles/trajectory/free_surface/value"][-1]
assert v.shape == (256,) and np.all(v > 0) and np.all(np.isfinite(v)), v
assert np.all(s > 0)
# a cavity's surface to volume ratio is at least that of a ball of the same volume
assert np.all(s >= (36 * np.pi * v**2) ** (1 / 3) * (1 - 1e-9))
import json
prov = json.loads(f["parameters/provenance"][()])
assert prov[-1]["tool"] == "freevol" and prov[-1]["result"]["diameter_scale"] == 1.0, prov[-1]
PY
}

@test "freevol: reads a pipe, and a selection computes only those spheres" {
  run -0 --separate-stderr bash -c "cat '$D/hs.h5' | timeout 60 freevol - --select 0-9,20 -o sel.h5"
  [ "$(summary_field "d['work']['particles']")" = 11 ]
  $PY -c "
import h5py, numpy as np
v = h5py.File('sel.h5')['particles/trajectory/free_volume/value'][-1]
assert np.isfinite(v[:10]).all() and np.isfinite(v[20]) and np.isnan(v[10:20]).all() and np.isnan(v[21:]).all()"
}

@test "freevol: averages over files with error bars (JSON), geometric pressure near Carnahan-Starling" {
  run -0 --separate-stderr t freevol --format json "$D/hs.h5" "$D/hs2.h5" -o pvf.json
  $PY - <<'PY'
import json
j = json.load(open("pvf.json"))
assert j["samples"] == 2 and len(j["per_frame"]) == 2
assert len(j["bins"]["density"]) == len(j["bins"]["density_err"]) == 108
# Normalised per particle: sum density * dv = closed fraction (all within range).
tot = sum(d * (h - l) for d, l, h in zip(j["bins"]["density"], j["bins"]["v_lo"], j["bins"]["v_hi"]))
assert abs(tot - 1) < 1e-12, tot
# 1 + (sigma/6) <s_f/v_f> against CS 13.0 (short runs of 256 spheres: 10 %)
assert abs(j["eos_geometric"] / 13.0 - 1) < 0.1, j["eos_geometric"]
PY
}

@test "freevol: a sheared box gives the same free volumes at tilt xz and after a box flip (xz - lx)" {
  $PY - "$D/hs.h5" <<'PY'
import h5py, numpy as np, sys, shutil
for name, shift in (("tilt.h5", 0.0), ("flip.h5", -1.0)):
    shutil.copy(sys.argv[1], name)
    f = h5py.File(name, "r+")
    e = f["particles/trajectory/box/edges/value"]
    x = f["particles/trajectory/position/value"]
    E = e[-1].copy(); L = E[0, 0]
    s = x[-1] @ np.linalg.inv(E)          # fractional coordinates (rows are box vectors)
    E[2, 0] = 0.31 * L                    # shear the cell: tilt xz = 0.31 lx
    pos = s @ E
    E[2, 0] += shift * L                  # the same lattice, flipped
    e[-1] = E; x[-1] = pos
    f["particles/trajectory/box/shear_strain/value"][-1] = 0.31 * L / E[2, 2]  # strain kept across the flip
    f.close()
PY
  # The affine shear brings some pairs closer: freevol shrinks the exclusion diameter.
  run -0 --separate-stderr t freevol tilt.h5 -o tilt.out.h5
  run -0 --separate-stderr t freevol flip.h5 -o flip.out.h5
  $PY -c "
import h5py, numpy as np
a = h5py.File('tilt.out.h5')['particles/trajectory/free_volume/value'][-1]
b = h5py.File('flip.out.h5')['particles/trajectory/free_volume/value'][-1]
fin = np.isfinite(a)
assert (fin == np.isfinite(b)).all() and fin.sum() > 200
assert np.allclose(a[fin], b[fin], rtol=1e-9, atol=0), np.abs(a[fin] / b[fin] - 1).max()"
}

@test "freevol: soft-sphere overlaps shrink the exclusion diameter (recorded), or are refused" {
  printf '3\nLattice="6 0 0 0 6 0 0 0 6" Properties=species:S:1:pos:R:3\nX 1 1 1\nX 1.99999 1 1\nX 1 2.5 1\n' > soft.xyz
  run -0 --separate-stderr t freevol soft.xyz --max-extent 2.5 -o soft.csv
  $PY -c "import sys; s = float(sys.argv[1]); assert abs(s - 0.99999 * (1 - 1e-9)) < 1e-14, s" \
    "$(summary_field "d['error']['diameter_scale_min']")"
  run -65 --separate-stderr t freevol soft.xyz --overlaps refuse -o no.csv
  assert_one_line_error freevol "overlap"
  assert_no_output no.csv
  run -65 --separate-stderr t freevol soft.xyz --diameter-scale 1 -o no.csv
  assert_one_line_error freevol "exclusion sphere"
}

@test "freevol: a dilute fluid's cavities are open, reported as inf, never as numbers" {
  gen-hs -n 64 --phi 0.15 --equil-sweeps 20 --sweeps 0 --seed 1 -o dilute.h5 2>/dev/null
  run -0 --separate-stderr t freevol dilute.h5 -o dilute.out.h5
  [ "$(summary_field "d['work']['open']")" = 64 ]
  $PY -c "
import h5py, numpy as np
v = h5py.File('dilute.out.h5')['particles/trajectory/free_volume/value'][-1]
assert np.isinf(v).all()"
}

@test "freevol: bad options are usage errors (exit 2)" {
  run -2 --separate-stderr t freevol "$D/hs.h5" --select 0-999 -o x.csv
  assert_one_line_error freevol "--select"
  run -2 --separate-stderr t freevol "$D/hs.h5" "$D/hs2.h5" -o x.h5
  assert_one_line_error freevol "exactly one input"
  run -2 --separate-stderr t freevol "$D/hs.h5" --format pdf
  assert_one_line_error freevol "--format"
  run -2 --separate-stderr t freevol "$D/hs.h5" --max-extent -1
  assert_one_line_error freevol "--max-extent"
  assert_no_output x.csv
}

@test "freevol: a jammed Lubachevsky-Stillinger packing: tiny cavities, all closed, s_f consistent to 1e-4" {
  [ -x "$REPO/bin/ls-compress" ] || skip "ls-compress not built"
  # The fixture of this test: MC compression (gen-hs default until 2026-12-15); from the
  # event-driven route one rattler of this N = 128 packing has a cavity of ~2e-4.
  gen-hs -n 128 --phi 0.5 --compress-method mc --equil-sweeps 50 --sweeps 0 --seed 2 -o f.h5 2>/dev/null
  t ls-compress f.h5 --max-pressure 1e6 --unit-diameter -o jammed.h5 2>/dev/null
  run -0 --separate-stderr t freevol jammed.h5 --check 32 --format json -o j.json
  [ "$(summary_field "d['work']['closed'], d['error']['checked']")" = "128 32" ]
  $PY -c "import sys; e = float(sys.argv[1]); assert e < 1e-4, e" "$(summary_field "d['error']['value']")"
  # At P ~ 1e6 gaps are ~3e-6: cavities of order 1e-17 (rattlers' larger), far below a fluid's 1e-3.
  $PY -c "import json; j = json.load(open('j.json')); assert 0 < j['mean_v_f'] < 1e-8, j['mean_v_f']"
}

# An LS packing at reduced pressure 1e12 (cavities ~1e-12 sigma across), made once per test (~1 s).
ls_jammed_1e12() {
  gen-hs -n 128 --phi 0.45 --equil-sweeps 1000 --sweeps 0 --seed 6 -o f.h5 2>/dev/null
  ls-compress --rate 0.01 f.h5 -o jammed.h5 2>&1 | tail -n 1 |
    $PY -c "import json, sys; e = json.loads(sys.stdin.read())['error']; assert e['reduced_pressure'] > 1e11, e"
}
# The JSON summary of a refused run: the line before the error line.
refused_summary_field() { printf '%s\n' "$stderr" | tail -n 2 | head -n 1 | $PY -c "import json,sys; d=json.loads(sys.stdin.read()); print($1)"; }

@test "issue 12.10: freevol on an LS packing at P = 1e12: the s_f check within 5e-3 (was 2.9-7.2), rounding reported" {
  [ -x "$REPO/bin/ls-compress" ] || skip "ls-compress not built"
  ls_jammed_1e12
  run -0 --separate-stderr t freevol jammed.h5 --check 32 --accept-inaccurate --format json -o j.json
  [ "$(summary_field "d['work']['closed'], d['error']['checked']")" = "128 32" ]
  # Measured 8.1e-4 (2.9 before the fix; 2e-5 and 8e-5 at N = 256 and 512).
  $PY -c "import sys; e = float(sys.argv[1]); assert 0 < e < 5e-3, e" "$(summary_field "d['error']['value']")"
  # The rounding of the cell geometry, which the check cannot see: v_f changes by ~1e-2 under a
  # translation (measured 9.4e-3; 5e-14 in a fluid).
  $PY -c "import sys; e = float(sys.argv[1]); assert 1e-6 < e < 3e-2, e" "$(summary_field "d['error']['translation']")"
  # The mean is a rattler's (1e-9); a fluid's is 1e-3.
  $PY -c "import json; j = json.load(open('j.json')); assert 0 < j['mean_v_f'] < 1e-6, j['mean_v_f']"
}

@test "issue 12.10: a result above --max-error is never called ok: refused (exit 1, nothing written) or kept on request" {
  [ -x "$REPO/bin/ls-compress" ] || skip "ls-compress not built"
  ls_jammed_1e12
  run -1 --separate-stderr t freevol jammed.h5 --max-error 1e-6 -o no.csv
  [ "$(refused_summary_field "d['status']")" = inaccurate ]
  $PY -c "import sys; e = float(sys.argv[1]); assert e > 1e-6, e" "$(refused_summary_field "d['error']['value']")"
  [[ $(printf '%s\n' "$stderr" | tail -n 1) == "freevol: error: error measure "*" is above --max-error 1e-06"* ]]
  # The message names where the worst measure sits (issue 25): the file, the frame, the particle.
  [[ $(printf '%s\n' "$stderr" | tail -n 1) == "freevol: error: error measure "*" at jammed.h5 frame 0 particle "[0-9]*" (the "*" check) is above"* ]]
  assert_no_output no.csv
  run -0 --separate-stderr t freevol jammed.h5 --max-error 1e-6 --accept-inaccurate -o yes.csv
  [ "$(summary_field "d['status'], d['error']['max_error']")" = "inaccurate 1e-06" ]
  grep -q '^v_lo,v_hi,v,density,density_err' yes.csv
  # The same packing within the bound is ok.
  run -0 --separate-stderr t freevol jammed.h5 --max-error 0.5 -o ok.csv
  [ "$(summary_field "d['status']")" = ok ]
}

@test "issue 25: the default study's sheared phi = 0.45 state with near-contacts: every cavity checked, s_f > 0, exit 0" {
  # Refused before with an error measure of 1.25e8 (three cavities with negative s_f, and
  # windows that open within the check's step).
  run -0 --separate-stderr t freevol "$REPO/tests/data/sheared-phi045-near-contacts.xyz" --check 256 --max-error 1e-4 --format h5md -o fv.h5
  $PY -c "import sys; e = float(sys.argv[1]); assert 0 < e < 1e-4, e" "$(summary_field "d['error']['value']")"
  [ "$(summary_field "d['error']['checked'] + d['error']['at_transition'] + d['error']['unresolved']")" -ge 250 ]
  $PY - <<'PY'
import h5py, numpy as np
f = h5py.File("fv.h5")
v = f["particles/trajectory/free_volume/value"][-1]; s = f["particles/trajectory/free_surface/value"][-1]
closed = np.isfinite(v)
assert closed.sum() > 200 and (v[closed] > 0).all() and (s[closed] > 0).all(), (closed.sum(), s[closed].min())
PY
}
