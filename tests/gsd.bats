#!/usr/bin/env bats
# GSD (HOOMD-blue's format) through sj-convert (issue 29.8): python3-gsd reads what we write
# (N, box, positions to float32, steps, frames), we read what python3-gsd writes (a triclinic
# box, several frames), the round trip H5MD -> GSD -> H5MD keeps the strain and the provenance
# exactly, the contacts survive float32, and damaged files are refused with one line.
bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export W="$BATS_FILE_TMPDIR/w"
  mkdir -p "$W"
  make_fixtures "$W"
  # A sheared state: 3 frames (steps 2, 4, 6) whose positions leave the box (unwrapped), a tilted
  # box; and a DEM run from it, which has velocities.
  $PY "$REPO/scripts/random_centres.py" 40 0.66 1 "$W/rc.xyz"
  aqs-shear --strain 0.006 --dgamma 1e-3 --snapshot-every 0.002 --contacts 1e-5 "$W/rc.xyz" -o "$W/aqs.h5md" 2>/dev/null
  dem-friction --mu 0.5 --time 1 --record-every 0.1 "$W/aqs.h5md" -o "$W/dem.h5md" 2>/dev/null
  for f in fluid.h5 aqs.h5md dem.h5md; do sj-convert "$W/$f" -o "$W/${f%.*}.gsd" 2>/dev/null; done
}
setup() { load helpers; cd "$BATS_TEST_TMPDIR"; }

gsd_available() { $PY -c "import gsd.hoomd" 2>/dev/null || skip "python3-gsd is not installed (apt-get install python3-gsd)"; }

# The comparison of an H5MD file (argv 1) with the GSD file made from it (argv 2), as python3-gsd
# reads it: frames, steps, N, the box (HOOMD's tilt factors), positions wrapped into the box
# centred at the origin (to float32: 1e-6 of the box, through the minimum image), velocities,
# diameters, the exact strain in log/shearjam/shear_strain. Prints "ok FRAMES".
GSD_VS_H5MD='
import sys, h5py, json, numpy as np, gsd.hoomd
h = h5py.File(sys.argv[1], "r")["particles/trajectory"]
t = gsd.hoomd.open(sys.argv[2], "rb")
edges, pos = h["box/edges/value"][()], h["position/value"][()]
vel = h["velocity/value"][()] if "velocity" in h else None
steps, strain = h["position/step"][()], h["box/shear_strain/value"][()]
assert len(t) == len(edges), (len(t), len(edges))
for k, s in enumerate(t):
    H = edges[k].T                      # columns a, b, c
    lx, ly, lz, xy, xz, yz = H[0, 0], H[1, 1], H[2, 2], H[0, 1], H[0, 2], H[1, 2]
    assert s.particles.N == pos.shape[1], (s.particles.N, pos.shape)
    assert s.configuration.step == steps[k], (s.configuration.step, steps[k])
    want = np.array([lx, ly, lz, xy / ly, xz / lz, yz / lz])
    assert np.allclose(s.configuration.box, want, rtol=1e-7, atol=1e-7), (s.configuration.box, want)
    f = np.linalg.solve(H, pos[k].T).T - 0.5
    f -= np.floor(f + 0.5)              # [-1/2, 1/2): the box centred at the origin
    centred = f @ H.T
    d = np.linalg.solve(H, (s.particles.position.astype(float) - centred).T).T
    d -= np.round(d)
    err = np.abs(d @ H.T).max()
    assert err < 1e-6 * lx, ("positions", err)
    fs = np.linalg.solve(H, s.particles.position.astype(float).T).T   # inside, as HOOMD requires
    assert fs.min() >= -0.5 and fs.max() < 0.5, (fs.min(), fs.max())
    assert np.allclose(s.particles.diameter, h["diameter"][()], rtol=1e-7)
    if vel is not None:
        assert np.allclose(s.particles.velocity, vel[k], rtol=1e-6, atol=1e-6 * np.abs(vel[k]).max())
    else:
        assert "particles/velocity" not in t.file.find_matching_chunk_names("particles/")
    assert s.log["shearjam/shear_strain"][0] == strain[k], (s.log["shearjam/shear_strain"], strain[k])
print("ok", len(t))
'

@test "GSD written: python3-gsd reads N, box, positions (float32, centred box), velocities, steps and every frame" {
  gsd_available
  run -0 $PY -c "$GSD_VS_H5MD" "$W/aqs.h5md" "$W/aqs.gsd"
  assert_output "ok 3"
  run -0 $PY -c "$GSD_VS_H5MD" "$W/dem.h5md" "$W/dem.gsd"
  assert_output --regexp '^ok [0-9]+$'
  [[ $output != "ok 1" ]]
  run -0 $PY -c "$GSD_VS_H5MD" "$W/fluid.h5" "$W/fluid.gsd"
  assert_output "ok 1"
  # The file layer and schema HOOMD-blue checks, and the chunks of frame 0.
  run -0 $PY -c "
import gsd.fl
f = gsd.fl.open('$W/aqs.gsd', 'rb')
print(f.gsd_version, f.schema, f.schema_version, f.application.split()[0])
print(' '.join(sorted(f.find_matching_chunk_names(''))))"
  assert_line --index 0 "(2, 0) hoomd (1, 4) shearjam"
  assert_line --index 1 "configuration/box configuration/dimensions configuration/step log/shearjam/box log/shearjam/diameter log/shearjam/provenance log/shearjam/shear_strain log/shearjam/time particles/N particles/diameter particles/image particles/position particles/typeid particles/types"
  # The one warning of a GSD write, and the summary's error measure.
  run -0 --separate-stderr sj-convert "$W/fluid.h5" -o f.gsd
  [[ $(grep -c "warning: GSD stores float32: positions to ~1e-7 of the box; use H5MD for exact states" <<< "$stderr") == 1 ]]
  [[ $(summary_field "d['error']['measure']") == *float32* ]]
  # auto by extension; --format gsd whatever the name; other tools refuse a .gsd name.
  run -0 $PY -c "print(open('f.gsd','rb').read(8).hex())"
  assert_output "df65df65df65df65"
  sj-convert "$W/fluid.h5" --format gsd -o f.bin 2>/dev/null
  run -0 $PY -c "print(open('f.bin','rb').read(8).hex())"
  assert_output "df65df65df65df65"
  run -2 --separate-stderr gen-hs -n 10 --phi 0.1 -o x.gsd
  assert_one_line_error gen-hs "x.gsd names a gsd file"
  assert_no_output x.gsd
}

@test "GSD read: a python3-gsd trajectory (triclinic, 4 frames, two types) converts to H5MD to float32, the strain from the tilt" {
  gsd_available
  $PY - py.gsd <<'PYEOF'
import gsd.hoomd, numpy as np, sys
rng = np.random.default_rng(5)
N, L = 30, [6.0, 5.0, 7.0]
t = gsd.hoomd.open(sys.argv[1], "wb")
for k in range(4):
    s = gsd.hoomd.Snapshot()
    s.configuration.step = 100 * k + 7
    s.configuration.box = L + [0.1, 0.05 * k + 0.01, 0.02]      # HOOMD tilt factors xy, xz, yz
    s.particles.N = N
    s.particles.types = ["A", "B"]
    s.particles.typeid = [i % 2 for i in range(N)]
    s.particles.diameter = [1.0 if i % 2 == 0 else 0.8 for i in range(N)]
    f = np.array([[(i % 3 + 0.5) / 3, (i // 3 % 2 + 0.5) / 2, (i // 6 + 0.5) / 5] for i in range(N)]) - 0.5
    f += rng.uniform(-0.01, 0.01, f.shape)
    box = s.configuration.box
    H = np.array([[L[0], box[3] * L[1], box[4] * L[2]], [0, L[1], box[5] * L[2]], [0, 0, L[2]]])
    s.particles.position = f @ H.T
    s.particles.velocity = rng.normal(size=(N, 3))
    t.append(s)
t.close()
PYEOF
  run -0 --separate-stderr sj-convert --info py.gsd
  run -0 $PY -c "
import json, sys
d = json.loads(sys.argv[1])
b = d['box']
print(d['n'], d['frames'], d['has_velocity'], round(b['lx'], 6), round(b['ly'], 6), round(b['lz'], 6), round(b['xy'], 6), round(b['xz'], 6), round(b['yz'], 6), round(d['shear_strain'], 6))" "$output"
  assert_output "30 4 True 6.0 5.0 7.0 0.5 1.12 0.14 0.16"
  [[ $stderr == *"positions in py.gsd are GSD float32"* ]]
  run -0 --separate-stderr sj-convert py.gsd -o py.h5md
  run -0 $PY - py.gsd py.h5md <<'PYEOF'
import sys, h5py, numpy as np, gsd.hoomd
t = gsd.hoomd.open(sys.argv[1], "rb")
h = h5py.File(sys.argv[2], "r")
g = h["particles/trajectory"]
edges, pos, vel = g["box/edges/value"][()], g["position/value"][()], g["velocity/value"][()]
assert len(edges) == len(t) == 4
for k, s in enumerate(t):
    lx, ly, lz, xy, xz, yz = s.configuration.box.astype(float)
    H = np.array([[lx, xy * ly, xz * lz], [0, ly, yz * lz], [0, 0, lz]])
    assert np.allclose(edges[k].T, H, rtol=1e-7, atol=1e-7), (edges[k].T, H)
    assert abs(g["box/shear_strain/value"][k] - xz) < 1e-7, (g["box/shear_strain/value"][k], xz)   # xz/lz
    assert g["position/step"][k] == s.configuration.step
    # ours: the corner at the origin, wrapped into the box; the same place to float32
    ours = pos[k]
    fr = np.linalg.solve(H, ours.T).T
    assert fr.min() >= 0 and fr.max() < 1, (fr.min(), fr.max())
    d = np.linalg.solve(H, (ours - (s.particles.position.astype(float) + H.sum(axis=1) / 2)).T).T
    d -= np.round(d)
    assert np.abs(d @ H.T).max() < 1e-6 * lx, np.abs(d @ H.T).max()
    assert np.allclose(vel[k], s.particles.velocity, rtol=0, atol=1e-12)
assert np.allclose(g["diameter"][()], t[0].particles.diameter, rtol=0, atol=1e-12)
print("ok")
PYEOF
  assert_output ok
  [[ $stderr == *"positions in py.gsd are GSD float32"* ]]
  # The conversion records where its positions came from.
  run -0 h5 py.h5md "print(json.loads(f['parameters/provenance'][()])[-1]['result']['input_notes'][0])"
  assert_output --partial "positions in py.gsd are GSD float32"
  # From stdin: recognised by its first bytes.
  run -0 --separate-stderr sj-convert --info - < py.gsd
  [[ $output == *'"frames": 4'* ]]
}

@test "GSD round trip H5MD -> GSD -> H5MD: strain, box, diameters, steps, times and provenance exact, positions to 1e-6 of the box" {
  for f in aqs dem; do
    sj-convert "$W/$f.gsd" -o "$f.h5md" 2>/dev/null
    run -0 $PY - "$W/$f.h5md" "$f.h5md" <<'PYEOF'
import sys, h5py, json, numpy as np
a, b = (h5py.File(p, "r") for p in sys.argv[1:])
ga, gb = a["particles/trajectory"], b["particles/trajectory"]
for key in ["box/shear_strain/value", "box/edges/value", "diameter", "position/step", "position/time"]:
    x, y = ga[key][()], gb[key][()]
    assert x.shape == y.shape and (x == y).all(), (key, x, y)
E, x, y = ga["box/edges/value"][()], ga["position/value"][()], gb["position/value"][()]
for k in range(len(E)):
    H = E[k].T
    d = np.linalg.solve(H, (y[k] - x[k]).T).T
    d -= np.round(d)
    err = np.abs(d @ H.T).max() / H[0, 0]
    assert 0 < err < 1e-6, ("positions", k, err)
if "velocity" in ga:
    va, vb = ga["velocity/value"][()], gb["velocity/value"][()]
    assert np.abs(va - vb).max() <= 1e-6 * np.abs(va).max()
pa, pb = (json.loads(f["parameters/provenance"][()]) for f in (a, b))
assert pb[:len(pa)] == pa and len(pb) == len(pa) + 2, (len(pa), len(pb))
assert [r["tool"] for r in pb[len(pa):]] == ["sj-convert", "sj-convert"]
assert "GSD float32" in pb[-1]["result"]["input_notes"][0], pb[-1]["result"]
print("ok", len(E))
PYEOF
    assert_output --regexp '^ok [0-9]+$'
  done
  # A state whose strain is past a box flip: the tilt keeps it only modulo the flip.
  sj-convert --frame -1 "$W/aqs.h5md" -o one.xyz 2>/dev/null
  sed -i '2s/shear_strain=[^ ]*/shear_strain=1.006/' one.xyz     # the same tilt, one flip on (a cube)
  sj-convert one.xyz -o one.gsd 2>/dev/null
  sj-convert one.gsd -o one.h5md 2>/dev/null
  run -0 h5 one.h5md "print(f['particles/trajectory/box/shear_strain/value'][-1])"
  assert_output "1.006"
}

@test "GSD: fabric gives the H5MD file's contact numbers (gaps checked to be away from the tolerance by more than float32 moves them)" {
  for tol in 1e-5 0.05; do
    fabric --tol $tol --format json "$W/fluid.h5" -o h.json 2>/dev/null
    fabric --tol $tol --format json "$W/fluid.gsd" -o g.json 2>/dev/null
    run -0 $PY - "$W/fluid.h5" $tol h.json g.json <<'PYEOF'
import sys, json, h5py, numpy as np
path, tol = sys.argv[1], float(sys.argv[2])
g = h5py.File(path, "r")["particles/trajectory"]
H, x, d = g["box/edges/value"][-1].T, g["position/value"][-1], g["diameter"][()]
dx = x[:, None, :] - x[None, :, :]
s = np.linalg.solve(H, dx.reshape(-1, 3).T).T
s -= np.round(s)
r = np.linalg.norm(s @ H.T, axis=1).reshape(len(x), len(x))
gap = r - (d[:, None] + d[None, :]) / 2
iu = np.triu_indices(len(x), 1)
margin = np.abs(gap[iu] - tol).min()
assert margin > 1e-5, ("a gap within float32 reach of the tolerance: the check would say nothing", margin)
a, b = (json.load(open(p))["mean"] for p in sys.argv[3:])
assert a.keys() == b.keys()
exact = [k for k in a if k in ("phi", "Z", "Z_non_rattler", "rattler_fraction") or k.startswith("P(Z=")]
for k in exact:
    assert a[k]["mean"] == b[k]["mean"], (k, a[k], b[k])
for k in a:
    if a[k]["mean"] is not None and k not in exact:
        assert abs(a[k]["mean"] - b[k]["mean"]) < 1e-5, (k, a[k], b[k])
print("Z", a["Z"]["mean"])
PYEOF
    assert_output --regexp '^Z [0-9.]+$'
    [[ $tol == 1e-5 || $output != "Z 0.0" ]]   # at 0.05 the fluid has contacts to compare
  done
}

@test "GSD damaged: truncated, a flipped magic number, corrupt index or chunks, N disagreeing, NaN positions: one line naming the file, exit 65, no output" {
  local good="$W/aqs.gsd" size
  size=$(stat -c %s "$good")
  head -c 100 "$good" > t-header.gsd
  head -c 4 "$good" > t-magic.gsd
  head -c 1000 "$good" > t-data.gsd
  head -c $((size - 10)) "$good" > t-names.gsd
  $PY -c "b = bytearray(open('$good', 'rb').read()); b[0] ^= 0x01; open('flip.gsd', 'wb').write(b)"
  # The index beyond the end, and a chunk (the first entry's) beyond the end.
  $PY - "$good" <<'PYEOF'
import struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
index_at = struct.unpack_from("<Q", b, 8)[0]
c = bytearray(b); struct.pack_into("<Q", c, 8, len(b) - 64); open("index.gsd", "wb").write(c)
c = bytearray(b); struct.pack_into("<q", c, index_at + 16, len(b) - 4); open("chunk.gsd", "wb").write(c)
PYEOF
  local cases=(t-header.gsd t-magic.gsd t-data.gsd t-names.gsd flip.gsd index.gsd chunk.gsd)
  local expect=("truncated GSD file" "truncated GSD file" "index lies beyond the end" "name list lies beyond the end"
                "without GSD's magic number" "index lies beyond the end" "lies beyond the end of the file")
  if $PY -c "import gsd.fl" 2>/dev/null; then
    # Written by python3-gsd's own file layer: data after the index, so a cut falls in the data.
    $PY - <<'PYEOF'
import gsd.fl, gsd.hoomd, numpy as np
def frame(name, n, pos, box=(4, 4, 4, 0, 0, 0)):
    with gsd.fl.open(name, "wb", application="test", schema="hoomd", schema_version=[1, 4]) as f:
        f.write_chunk("configuration/box", np.array(box, dtype=np.float32))
        f.write_chunk("particles/N", np.array([n], dtype=np.uint32))
        f.write_chunk("particles/position", np.asarray(pos, dtype=np.float32))
        f.end_frame()
frame("n.gsd", 5, [[0, 0, 0], [1, 1, 1], [2, 2, 2], [-1, -1, -1]])
frame("n2.gsd", 3, [[0, 0, 0], [1, 1, 1], [2, 2, 2], [-1, -1, -1]])
frame("nan.gsd", 3, [[0, 0, 0], [1, np.nan, 1], [-1, -1, -1]])
frame("ok.gsd", 3, [[0, 0, 0], [1, 1, 1], [-1, -1, -1]])
with gsd.fl.open("schema.gsd", "wb", application="test", schema="other", schema_version=[1, 0]) as f:
    f.write_chunk("particles/N", np.array([1], dtype=np.uint32)); f.end_frame()
PYEOF
    run -0 --separate-stderr sj-convert --info ok.gsd                   # the good one of the three is read
    head -c $(( $(stat -c %s ok.gsd) - 20 )) ok.gsd > t-py.gsd
    cases+=(n.gsd n2.gsd nan.gsd schema.gsd t-py.gsd)
    expect+=("particles/position of frame 0 is 4x3, but particles/N is 5" "particles/position of frame 0 is 4x3, but particles/N is 3"
             "particle 1 has a NaN or infinite position"
             "schema 'other'" "lies beyond the end of the file")
  fi
  for k in "${!cases[@]}"; do
    run -65 --separate-stderr sj-convert "${cases[$k]}" -o out.h5md
    assert_one_line_error sj-convert "${cases[$k]}"
    [[ $stderr == *"${expect[$k]}"* ]] || { echo "${cases[$k]}: expected '${expect[$k]}': $stderr"; return 1; }
    assert_no_output out.h5md
  done
  # Every tool reads GSD, and refuses a damaged one the same way.
  run -65 --separate-stderr fabric --tol 1e-5 t-data.gsd -o out.csv
  assert_one_line_error fabric t-data.gsd
  assert_no_output out.csv
}

@test "GSD is never written to a terminal" {
  command -v script >/dev/null || skip "script(1) not available"
  run script -qec "sj-convert --format gsd $W/fluid.h5" /dev/null
  [[ $status -eq 2 ]]
  assert_output --partial "refusing to write binary GSD to a terminal"
  # and a pipe takes it
  run -0 bash -c "sj-convert --format gsd $W/fluid.h5 2>/dev/null | sj-convert --info - 2>/dev/null |
                  $PY -c 'import json, sys; d = json.load(sys.stdin); print(d[\"n\"], d[\"source\"])'"
  assert_output "64 <stdin>"
}
