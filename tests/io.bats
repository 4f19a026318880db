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
edges = f["particles/trajectory/box/edges/value"][-1]
pos = f["particles/trajectory/position/value"][-1]
assert pos.shape == (80, 3) and pos.dtype == np.float64
assert edges.shape == (3, 3)
phi = 80 * np.pi / 6 / abs(np.linalg.det(edges))
assert abs(phi - 0.26) < 1e-12, phi
assert np.all(f["particles/trajectory/diameter"][()] == 1.0)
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
  run -1 cmp -s r1/out.h5 r5/out.h5   # a different seed must change the data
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
a = h5py.File('$FIX/fluid.h5')['particles/trajectory/position/value'][()]
b = h5py.File('x2.h5')['particles/trajectory/position/value'][()]
print(np.array_equal(a, b))"
  assert_output "True"
}

@test "a sheared box keeps its exact strain through both formats, across a flip" {
  # strain 0.8 in a box of side 4: tilt 3.2 reduced to -0.8, the strain still 0.8
  printf '2\nLattice="4 0 0 0 4 0 -0.8 0 4" Properties=species:S:1:pos:R:3 shear_strain=0.8\nX 0.5 0.5 0.5\nX 2 2 2\n' > s.xyz
  sj-convert s.xyz -o s.h5 2>/dev/null
  run -0 $PY -c "import h5py; f=h5py.File('s.h5'); print(f['particles/trajectory/box/shear_strain/value'][-1], f['particles/trajectory/box/edges/value'][-1][2][0])"
  assert_output "0.8 -0.8"
  run -0 --separate-stderr sj-convert --info s.h5
  assert_output --partial '"shear_strain": 0.8'
  # and back to extended XYZ: the strain and the reduced tilt as they came in
  sj-convert s.h5 -o back.xyz 2>/dev/null
  $PY -c "import re; c = open('back.xyz').read().split(chr(10))[1]
lat = [float(x) for x in re.search(r'Lattice=\"([^\"]*)\"', c).group(1).split()]
strain = float(re.search(r'shear_strain=(\S+)', c).group(1))
assert lat == [4, 0, 0, 0, 4, 0, -0.8, 0, 4] and strain == 0.8, (lat, strain)"
  # a strain that does not match the tilt is refused
  printf '2\nLattice="4 0 0 0 4 0 -0.8 0 4" Properties=species:S:1:pos:R:3 shear_strain=0.5\nX 0.5 0.5 0.5\nX 2 2 2\n' > bad.xyz
  run -65 --separate-stderr sj-convert bad.xyz -o bad.h5
  assert_one_line_error sj-convert "bad.xyz"
  assert_no_output bad.h5
}

@test "formats are recognised by their first bytes, not their names" {
  # The fluid as HDF5 named .xyz, as extended XYZ named .h5md and as a LAMMPS data file named
  # .h5, and each on stdin (no name at all): read as what the bytes are, the same description
  # (N, phi, box, strain, provenance, observables) and the same coordinates as the rightly
  # named file.
  sj-convert "$FIX/fluid.h5" -o fluid.data 2>/dev/null
  cp "$FIX/fluid.h5" really-hdf5.xyz
  cp "$FIX/fluid.xyz" really-xyz.h5md
  cp fluid.data really-lammps.h5
  info() { sj-convert --info "$1" 2>/dev/null | $PY -c 'import json, sys; d = json.load(sys.stdin); d.pop("source"); print(json.dumps(d, sort_keys=True))'; }
  local right wrong a b c
  for pair in "$FIX/fluid.h5 really-hdf5.xyz" "$FIX/fluid.xyz really-xyz.h5md" "fluid.data really-lammps.h5"; do
    read -r right wrong <<< "$pair"
    a=$(info "$right")
    b=$(info "$wrong")
    c=$(info - < "$wrong")
    [[ $b == "$a" ]] || { echo "$wrong is described as $b, $right as $a"; return 1; }
    [[ $c == "$a" ]] || { echo "$wrong on stdin is described as $c, $right as $a"; return 1; }
    # The fluid it is: 64 unit spheres at phi 0.30 in a cube.
    $PY -c "import json, sys; d = json.loads(sys.argv[1]); b = d['box']
assert d['n'] == 64 and abs(d['phi'] - 0.30) < 1e-12 and b['lx'] == b['ly'] == b['lz'] and b['xz'] == 0, d" "$b"
    sj-convert "$right" -o right.xyz 2>/dev/null
    sj-convert "$wrong" -o wrong.xyz 2>/dev/null
    cmp right.xyz wrong.xyz
  done
  # Read as HDF5, not as text that happened to parse: the provenance and the observables only
  # the H5MD file holds.
  $PY -c "import json, sys; d = json.loads(sys.argv[1])
assert [r['tool'] for r in d['provenance']] == ['gen-hs'] and d['observables'] == ['reduced_pressure'], d" "$(info really-hdf5.xyz)"
  $PY -c "import json, sys; d = json.loads(sys.argv[1]); assert d['provenance'] == [] and d['observables'] == [], d" "$(info really-xyz.h5md)"

  # Writing, the format is the one -o's extension names (whatever the input was), or --format's
  # over the name: seen in the first bytes, and each output reads back as the fluid.
  local ext
  for ext in h5 h5md xyz extxyz data lmp; do sj-convert really-xyz.h5md -o "out.$ext" 2>/dev/null; done
  sj-convert really-hdf5.xyz --format xyz -o forced.h5 2>/dev/null
  sj-convert really-lammps.h5 --format h5md -o forced.xyz 2>/dev/null
  run -0 $PY - <<'PY'
HDF5 = b"\x89HDF\r\n\x1a\n"
def head(name):
    return open(name, "rb").read()
for name in ["out.h5", "out.h5md", "forced.xyz"]:
    assert head(name)[:8] == HDF5, (name, head(name)[:8])
for name in ["out.xyz", "out.extxyz", "forced.h5"]:
    lines = head(name).split(b"\n")
    assert lines[0] == b"64" and lines[1].startswith(b"Lattice="), (name, lines[:2])
for name in ["out.data", "out.lmp"]:
    text = head(name)
    assert text.startswith(b"LAMMPS data file") and b"\n64 atoms\n" in text and b"Atoms # sphere" in text, (name, text[:80])
print("ok")
PY
  assert_output "ok"
  local f
  for f in out.h5 out.h5md out.xyz out.extxyz out.data out.lmp forced.h5 forced.xyz; do
    $PY -c "import json, sys; a, b = (json.loads(x) for x in sys.argv[1:])
assert all(a[k] == b[k] for k in ('n', 'phi', 'box', 'shear_strain')), (a, b)" "$(info "$f")" "$(info "$FIX/fluid.h5")"
  done
}

@test "every successful run ends with a one-line JSON summary on stderr" {
  run -0 --separate-stderr gen-hs -n 30 --phi 0.3 --equil-sweeps 5 --sweeps 50 -o a.h5
  [[ $(summary_field 'd["tool"]') == gen-hs ]]
  [[ $(summary_field 'd["status"]') == ok ]]
  [[ $(summary_field '"wall_s" in d and "work" in d and "error" in d') == True ]]
  [[ $(summary_field 'd["work"]["sweeps"] > 0') == True ]]
  # Every tool in bin/ on a valid file: the last stderr line is one JSON object naming the
  # tool, with its status, wall time, work and error (a failed run ends with one error line
  # instead: tests/contract.bats).
  local tool
  for tool in $(all_tools); do
    run -0 --separate-stderr t $(invoke_on_input "$tool" "$FIX/fluid.h5" "$BATS_TEST_TMPDIR/$tool.out.h5")
    [[ $(summary_field "d['tool'] == '$tool' and d['status'] == 'ok' and d['wall_s'] >= 0 and isinstance(d['work'], dict) and isinstance(d['error'], dict)") == True ]] ||
      { echo "$tool: last stderr line: $(printf '%s\n' "$stderr" | tail -n 1)"; return 1; }
  done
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
  $PY -c "import h5py; f = h5py.File('f.h5'); assert list(f['particles/trajectory/charge/value'][0]) == [0.5, -0.5]"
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

@test "sj-convert --frame -1 --no-series: the last state alone, bit for bit, that a DEM run starts from as from the original" {
  $PY "$REPO/scripts/random_centres.py" 40 0.66 1 rc.xyz
  aqs-shear --strain 0.006 --dgamma 1e-3 --snapshot-every 0.002 --contacts 1e-5 rc.xyz -o aqs.h5md 2>/dev/null
  run -0 --separate-stderr sj-convert --frame -1 --no-series aqs.h5md -o last.h5md
  [[ $(summary_field "d['work']['series_left_out']") -gt 3 ]]
  run -0 $PY - <<'PY'
import h5py, numpy as np
a, b = h5py.File("aqs.h5md"), h5py.File("last.h5md")
ga, gb = a["particles/trajectory"], b["particles/trajectory"]
assert gb["position/value"].shape[0] == 1 and ga["position/value"].shape[0] == 3
assert np.array_equal(ga["position/value"][-1], gb["position/value"][0])
assert np.array_equal(ga["box/edges/value"][-1], gb["box/edges/value"][0])
assert np.array_equal(ga["diameter"][()], gb["diameter"][()])
# The per-step series are gone; /observables keeps only the strain of the frame (the rest of
# /observables is derived from the series at the frames' steps).
assert len(a["series"]) > 3 and len(b.get("series", {})) == 0, list(b.get("series", {}))
assert list(b["observables"]) == ["shear_strain"], list(b["observables"])
assert "connectivity" in b
print("ok")
PY
  assert_output "ok"
  # The provenance keeps the run that made the state, and adds the conversion.
  run -0 --separate-stderr sj-convert --info last.h5md
  run -0 $PY -c "import json,sys; p=json.loads(sys.argv[1])['provenance']; print(','.join(r['tool'] for r in p))" "$output"
  [[ "$output" == *aqs-shear*sj-convert* ]]
  dem-friction --mu 0.5 --time 1 --record-every 0.1 --reproducible aqs.h5md -o d1.h5md 2>/dev/null
  dem-friction --mu 0.5 --time 1 --record-every 0.1 --reproducible last.h5md -o d2.h5md 2>/dev/null
  run -0 $PY -c "
import h5py, numpy as np
x = [h5py.File(f)['particles/trajectory/position/value'][-1] for f in ('d1.h5md', 'd2.h5md')]
assert np.array_equal(x[0], x[1]); print('same')"
  assert_output "same"
  run -2 sj-convert --no-series --info aqs.h5md
}

@test "sj-convert --series-every K: every K-th row of each series, the frames' rows and the last; frames exact; /observables intact" {
  $PY "$REPO/scripts/random_centres.py" 40 0.66 1 rc.xyz
  aqs-shear --strain 0.05 --dgamma 1e-3 --snapshot-every 0.007 --contacts 1e-5 rc.xyz -o aqs.h5md 2>/dev/null
  run -0 --separate-stderr sj-convert --series-every 10 aqs.h5md -o thin.h5md
  [[ $(summary_field "d['work']['series_every']") -eq 10 ]]
  run -0 $PY - <<'PY'
import h5py, numpy as np
a, b = h5py.File("aqs.h5md"), h5py.File("thin.h5md")
for k in ("position/value", "box/edges/value", "diameter"):
    assert np.array_equal(a["particles/trajectory/" + k][()], b["particles/trajectory/" + k][()]), k
frames = set(a["particles/trajectory/position/step"][()])
assert len(a["series"]) == len(b["series"]) > 3
for name in a["series"]:
    sa, sb = a["series/" + name], b["series/" + name]
    steps = sa["step"][()]
    keep = [k for k in range(len(steps)) if k % 10 == 0 or k == len(steps) - 1 or steps[k] in frames]
    assert np.array_equal(sb["step"][()], steps[keep]), name
    assert np.array_equal(sb["value"][()], sa["value"][()][keep]), name
    assert np.array_equal(sb["time"][()], sa["time"][()][keep]), name
    assert len(keep) < len(steps) / 3, (name, len(keep), len(steps))
# /observables (one row per frame, derived from the series at the frames' steps) is unchanged.
assert sorted(a["observables"]) == sorted(b["observables"]) and len(a["observables"]) > 3
for name in a["observables"]:
    assert np.array_equal(a["observables/%s/value" % name][()], b["observables/%s/value" % name][()]), name
print("ok")
PY
  assert_output "ok"
  run -2 sj-convert --series-every 0 aqs.h5md -o x.h5md
  assert_output --partial "--series-every 0: must be a count >= 1"
  run -2 sj-convert --series-every 5 --no-series aqs.h5md -o x.h5md
  run -2 sj-convert --series-every 5 --info aqs.h5md
  [[ ! -e x.h5md ]]
}
