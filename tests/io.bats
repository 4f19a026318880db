#!/usr/bin/env bats
# Particle files through pipes and into other programs: h5py, ASE (extended XYZ),
# byte reproducibility, provenance chains, box flips.
bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export FIX="$BATS_FILE_TMPDIR/fix"
  make_fixtures "$FIX"
}
setup() { load helpers; cd "$BATS_TEST_TMPDIR"; }

@test "pipe: gen-hs | gen-hs --from - | sj-convert gives extxyz that ASE reads" {
  run -0 --separate-stderr bash -c "gen-hs -n 100 --phi 0.45 --equil-sweeps 50 --sweeps 10 --seed 3 | gen-hs --from - --phi 0.30 | sj-convert > out.xyz"
  run -0 $PY - <<'PY'
import ase.io, numpy as np
a = ase.io.read("out.xyz")
assert len(a) == 100, len(a)
assert all(a.pbc)
v = a.cell.volume
phi = 100 * np.pi / 6 / v
assert abs(phi - 0.30) < 1e-12, phi
assert np.allclose(a.arrays["radius"], 0.5)
print("ok")
PY
  assert_output "ok"
}

@test "h5py opens our H5MD: box, positions, diameters, provenance chain" {
  run -0 --separate-stderr bash -c "gen-hs -n 80 --phi 0.40 --equil-sweeps 20 --sweeps 10 --seed 9 | gen-hs --from - --phi 0.26 -o chain.h5"
  run -0 $PY - <<'PY'
import h5py, json, numpy as np
f = h5py.File("chain.h5", "r")
assert list(f["h5md"].attrs["version"]) == [1, 1]
assert f["h5md/creator"].attrs["name"] == b"shearjam"   # fixed-length ASCII (H5MD 1.1)
edges = f["particles/all/box/edges/value"][-1]
pos = f["particles/all/position/value"][-1]
assert pos.shape == (80, 3) and pos.dtype == np.float64
assert edges.shape == (3, 3)
phi = 80 * np.pi / 6 / abs(np.linalg.det(edges))
assert abs(phi - 0.26) < 1e-12, phi
assert np.all(f["particles/all/diameter"][()] == 1.0)
prov = json.loads(f["parameters/provenance"][()])
assert [r["tool"] for r in prov] == ["gen-hs", "gen-hs"], prov
assert prov[0]["options"]["seed"] == "9" and prov[1]["options"]["from"] == "-"
assert "git" in prov[1] and "command" in prov[1] and "result" in prov[1]
# fractional coordinates in [0, 1): positions are wrapped into the cell
s = pos @ np.linalg.inv(edges)
assert s.min() >= 0 and s.max() < 1
print("ok")
PY
  assert_output "ok"
}

@test "same command and seed give identical bytes (--reproducible, and SOURCE_DATE_EPOCH)" {
  # The command line is part of the provenance, so run the very same command in two places.
  mkdir r1 r2 r3 r4 r5
  cmd="gen-hs -n 50 --phi 0.35 --equil-sweeps 30 --sweeps 30 --seed 5 --reproducible -o out.h5"
  (cd r1 && $cmd 2>/dev/null) && (cd r2 && $cmd 2>/dev/null)
  cmp r1/out.h5 r2/out.h5
  (cd r3 && SOURCE_DATE_EPOCH=0 gen-hs -n 50 --phi 0.35 --seed 5 -o out.h5 2>/dev/null)
  (cd r4 && SOURCE_DATE_EPOCH=0 gen-hs -n 50 --phi 0.35 --seed 5 -o out.h5 2>/dev/null)
  cmp r3/out.h5 r4/out.h5
  (cd r5 && ${cmd/--seed 5/--seed 6} 2>/dev/null)
  ! cmp -s r1/out.h5 r5/out.h5   # a different seed must change the data
}

@test "without --reproducible the file records the wall time of the run" {
  gen-hs -n 50 --phi 0.35 --equil-sweeps 10 --sweeps 10 -o a.h5 2>/dev/null
  run -0 $PY -c "import h5py,json; p=json.loads(h5py.File('a.h5')['parameters/provenance'][()]); print(p[-1]['result']['wall_s'] > 0)"
  assert_output "True"
}

@test "extxyz in, H5MD out, extxyz out: coordinates survive bit for bit" {
  sj-convert "$FIX/fluid.h5" -o x1.xyz 2>/dev/null
  sj-convert x1.xyz -o x2.h5 2>/dev/null
  sj-convert x2.h5 -o x3.xyz 2>/dev/null
  diff <(grep -v Lattice x1.xyz) <(grep -v Lattice x3.xyz)
  run -0 $PY -c "
import h5py, numpy as np
a = h5py.File('$FIX/fluid.h5')['particles/all/position/value'][()]
b = h5py.File('x2.h5')['particles/all/position/value'][()]
print(np.array_equal(a, b))"
  assert_output "True"
}

@test "a sheared box keeps its exact strain through both formats, across a flip" {
  # strain 0.8 in a box of side 4: tilt 3.2 reduced to -0.8, the strain still 0.8
  printf '2\nLattice="4 0 0 0 4 0 -0.8 0 4" Properties=species:S:1:pos:R:3 shear_strain=0.8\nX 0.5 0.5 0.5\nX 2 2 2\n' > s.xyz
  sj-convert s.xyz -o s.h5 2>/dev/null
  run -0 $PY -c "import h5py; f=h5py.File('s.h5'); print(f['particles/all/box/shear_strain/value'][-1], f['particles/all/box/edges/value'][-1][2][0])"
  assert_output "0.8 -0.8"
  run -0 --separate-stderr sj-convert --info s.h5
  assert_output --partial '"shear_strain": 0.8'
  # a strain that does not match the tilt is refused
  printf '2\nLattice="4 0 0 0 4 0 -0.8 0 4" Properties=species:S:1:pos:R:3 shear_strain=0.5\nX 0.5 0.5 0.5\nX 2 2 2\n' > bad.xyz
  run -65 --separate-stderr sj-convert bad.xyz -o bad.h5
  assert_one_line_error sj-convert "bad.xyz"
}

@test "formats are recognised by their first bytes, not their names" {
  cp "$FIX/fluid.h5" really-hdf5.xyz
  cp "$FIX/fluid.xyz" really-xyz.h5
  run -0 --separate-stderr sj-convert --info really-hdf5.xyz
  run -0 --separate-stderr sj-convert --info really-xyz.h5
  cat "$FIX/fluid.h5" | sj-convert --info - > /dev/null 2>&1
}

@test "every run ends with a one-line JSON summary on stderr" {
  run -0 --separate-stderr gen-hs -n 30 --phi 0.3 --equil-sweeps 5 --sweeps 50 -o a.h5
  [[ $(summary_field 'd["tool"]') == gen-hs ]]
  [[ $(summary_field 'd["status"]') == ok ]]
  [[ $(summary_field '"wall_s" in d and "work" in d and "error" in d') == True ]]
  [[ $(summary_field 'd["work"]["sweeps"] > 0') == True ]]
}

@test "issue 30.2: extended XYZ columns are read as declared or refused, never dropped in silence" {
  cd "$BATS_TEST_TMPDIR"
  # No Properties=: the default is species:S:1:pos:R:3; a fifth column (radii that give
  # phi 0.0024, not 0.300) was ignored and d = 1 assumed.
  printf '2\nLattice="4 0 0 0 4 0 0 0 4"\nA 1 1 1 0.01\nA 2 2 2 0.01\n' > noprop.xyz
  run -65 --separate-stderr sj-convert --info noprop.xyz
  assert_one_line_error sj-convert "noprop.xyz: line 3: more columns than the default species:S:1:pos:R:3"
  printf '2\nLattice="4 0 0 0 4 0 0 0 4"\nA 1 1 1\nA 2 2 2\n' > plain.xyz
  run -0 --separate-stderr sj-convert --info plain.xyz
  # More columns than Properties= declares: refused too.
  printf '2\nLattice="4 0 0 0 4 0 0 0 4" Properties=species:S:1:pos:R:3\nA 1 1 1 # a note\nA 2 2 2\n' > extra.xyz
  run -65 --separate-stderr sj-convert --info extra.xyz
  assert_one_line_error sj-convert "extra.xyz: line 3: more columns than Properties= declares: '#'"
  # Names the particle files use themselves, or no HDF5 name: a data error naming the column
  # (exit 70 "could not create group box" before, or a file gofr refused).
  for col in box position velocity .; do
    printf '2\nLattice="4 0 0 0 4 0 0 0 4" Properties=species:S:1:pos:R:3:%s:R:1\nA 1 1 1 0.5\nA 2 2 2 0.5\n' "$col" > c.xyz
    run -65 --separate-stderr sj-convert c.xyz -o c.h5
    assert_one_line_error sj-convert "the column '$col' cannot be kept"
    assert_no_output c.h5
  done
  # A column of several components that is not kept is named in a warning; one of one is kept.
  printf '2\nLattice="4 0 0 0 4 0 0 0 4" Properties=species:S:1:pos:R:3:force:R:3:charge:R:1\nA 1 1 1 0 0 1 0.5\nA 2 2 2 0 0 1 -0.5\n' > f.xyz
  run -0 --separate-stderr sj-convert f.xyz -o f.h5
  [[ $stderr == *"sj-convert: warning: f.xyz: column 'force' (3 components) is not kept"* ]]
  $PY -c "import h5py; f = h5py.File('f.h5'); assert list(f['particles/all/charge/value'][0]) == [0.5, -0.5]"
}

@test "issue 30.2: a cube whose Lattice is tilted by exactly 10 box lengths is the cube" {
  cd "$BATS_TEST_TMPDIR"
  printf '2\nLattice="4 0 0 0 4 0 40 0 4" Properties=species:S:1:pos:R:3\nA 1 1 1\nA 2 2 2\n' > tilt.xyz
  printf '2\nLattice="4 0 0 0 4 0 0 0 4" Properties=species:S:1:pos:R:3\nA 1 1 1\nA 2 2 2\n' > cube.xyz
  run -0 --separate-stderr sj-convert --info tilt.xyz
  $PY -c "import json, sys; b = json.loads(sys.argv[1])['box']; assert b == dict(lx=4.0, ly=4.0, lz=4.0, xy=0.0, xz=0.0, yz=0.0), b" "$output"
  # The same pair distances as the cube (it was refused as 0.398 wide).
  diff <(gofr --format csv tilt.xyz 2>/dev/null | grep -v '^#') <(gofr --format csv cube.xyz 2>/dev/null | grep -v '^#')
}
