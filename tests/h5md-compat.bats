#!/usr/bin/env bats
# H5MD 1.1 conformance of our files, MDAnalysis 2.4 (convert_units=False), checksums, and
# files written before 0.2 (tests/data/legacy-0.1-*.h5, made by the 0.1 tools).
bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export W="$BATS_FILE_TMPDIR/w"
  mkdir -p "$W"
  # A jammed start sheared in 4 steps with a snapshot every 2: 3 frames (steps 2, 4 and the
  # final 4 is one frame), contacts at the end; then 2 time units of frictional DEM.
  $PY "$REPO/scripts/random_centres.py" 40 0.66 1 "$W/rc.xyz"
  aqs-shear --strain 0.006 --dgamma 1e-3 --snapshot-every 0.002 --contacts 1e-5 "$W/rc.xyz" -o "$W/aqs.h5" 2>/dev/null
  dem-friction --mu 0.5 --time 2 --record-every 0.2 "$W/aqs.h5" -o "$W/dem.h5" 2>/dev/null
}
setup() { load helpers; cd "$BATS_TEST_TMPDIR"; }

mda_available() {
  $PY -c "import MDAnalysis" 2>/dev/null && return 0
  skip "python3-mdanalysis is not installed (apt-get install python3-mdanalysis)"
}

@test "H5MD 1.1: edges step/time are hard links to position's, particles_group is an object reference" {
  run -0 h5 "$W/aqs.h5" "
g = f['particles/trajectory']
same = lambda a, b: h5py.h5o.get_info(a.id).addr == h5py.h5o.get_info(b.id).addr
assert same(g['box/edges/step'], g['position/step']) and same(g['box/edges/time'], g['position/time'])
assert same(f['observables/shear_strain/step'], g['position/step'])
c = f['connectivity/contacts']
ref = c.attrs['particles_group']
assert isinstance(ref, h5py.Reference), type(ref)
assert f[ref] == g and c.shape[1] == 2 and c.shape[0] > 40
print('ok')"
  assert_output ok
}

@test "H5MD 1.1: fixed-length strings, the author a person, one particle group, reduced units and no false unit labels" {
  # The author: SHEARJAM_AUTHOR, else git's user.name, else $USER (no git config here).
  HOME="$BATS_TEST_TMPDIR" GIT_CONFIG_NOSYSTEM=1 USER=alice gen-hs -n 20 --phi 0.2 --sweeps 5 --equil-sweeps 5 -o user.h5md 2>/dev/null
  SHEARJAM_AUTHOR="Ada Lovelace" gen-hs -n 20 --phi 0.2 --sweeps 5 --equil-sweeps 5 -o named.h5md 2>/dev/null
  run -0 h5 user.h5md "print(f['h5md/author'].attrs['name'].decode(), h5py.File('named.h5md')['h5md/author'].attrs['name'].decode())"
  assert_output "alice Ada Lovelace"
  # every tool's output: the MC fluid, LS, AQS, DEM, DEM compression, force-balance's network
  ls-compress --phi 0.45 user.h5md -o ls.h5md 2>/dev/null
  dem-compress --mu 1 user.h5md -o dc.h5md 2>/dev/null
  force-balance --mu 1 --tol 1e-5 "$W/aqs.h5" -o fb.h5md 2>/dev/null
  for file in "$W/aqs.h5" "$W/dem.h5" user.h5md ls.h5md dc.h5md fb.h5md; do
    run h5 "$file" "
assert list(f['particles']) == ['trajectory'], list(f['particles'])    # one group, no second name
fixed = lambda o, k: h5py.check_string_dtype(o.attrs.get_id(k).dtype).length is not None
assert fixed(f['h5md/author'], 'name') and fixed(f['h5md/creator'], 'name') and fixed(f['h5md/creator'], 'version')
assert fixed(f['particles/trajectory/box'], 'boundary')
assert [b.decode() for b in f['particles/trajectory/box'].attrs['boundary']] == ['periodic'] * 3
labelled, unitless = [], []
def look(name, o):       # no H5MD unit attribute anywhere; a reduced unit on every value
    if 'unit' in o.attrs: labelled.append(name)
    if isinstance(o, h5py.Dataset) and (name.endswith('/value') or name.startswith('connectivity/contact_data/')) \\
       and 'reduced_unit' not in o.attrs: unitless.append(name)
f.visititems(look)
assert labelled == [] and unitless == [], (labelled, unitless)
ru = lambda p: f[p].attrs['reduced_unit']
assert ru('particles/trajectory/position/value') == ru('particles/trajectory/box/edges/value') == ru('particles/trajectory/diameter') == 'sigma'
print('ok')"
    assert_output ok
  done
  run -0 h5 "$W/aqs.h5" "
ru = lambda p: f[p].attrs['reduced_unit']
assert ru('series/shear_stress/value') == 'epsilon sigma-3' and ru('series/contact_number/value') == '1'
t = f['particles/trajectory/position/time']
assert ru('particles/trajectory/position/time') == '1 (shear strain)' and 'strain' in t.attrs['quantity']
assert np.array_equal(t[:], f['particles/trajectory/box/shear_strain/value'][:])
print('ok')"
  assert_output ok
  run -0 h5 "$W/dem.h5" "t = f['particles/trajectory/position/time']; print(t.attrs['reduced_unit'], t.attrs['quantity'], f['particles/trajectory/velocity/value'].attrs['reduced_unit'])"
  assert_output "tau simulation time sigma tau-1"
}

@test "time-dependent datasets can be extended by another writer (h5py appends a frame), and the tools read the result" {
  cp "$W/aqs.h5" grow.h5md
  run -0 $PY - <<'PY'
import h5py, numpy as np
with h5py.File("grow.h5md", "r+") as f:
    g = f["particles/trajectory"]
    fixed = []
    def look(name, o):
        if isinstance(o, h5py.Dataset) and name.split("/")[-1] in ("step", "time", "value") and o.maxshape[0] is not None:
            fixed.append(name)
    f.visititems(look)
    assert fixed == [], fixed
    t = g["position/value"].shape[0]
    for ds, row in ((g["position/value"], g["position/value"][-1] + 0.01), (g["position/step"], g["position/step"][-1] + 1),
                    (g["position/time"], g["position/time"][-1]), (g["box/edges/value"], g["box/edges/value"][-1]),
                    (g["box/shear_strain/value"], g["box/shear_strain/value"][-1])):
        ds.resize(t + 1, axis=0)
        ds[t] = row
print("appended")
PY
  assert_output appended
  run -0 --separate-stderr sj-convert --info grow.h5md
  run -0 $PY -c "import json, sys; d = json.loads(sys.argv[1]); print(d['frames'])" "$output"
  n=$(h5 "$W/aqs.h5" "print(f['particles/trajectory/position/value'].shape[0] + 1)")
  assert_output "$n"
}

@test "angular velocity is one [T,N,3] element and reads back as before" {
  run -0 h5 "$W/dem.h5" "g = f['particles/trajectory']; print(g['angular_velocity/value'].shape, sorted(k for k in g if k.startswith('angular')), g['angular_velocity/value'].attrs['reduced_unit'])"
  assert_output "(2, 40, 3) ['angular_velocity'] tau-1"
  sj-convert "$W/dem.h5" -o dem.xyz 2>/dev/null
  run -0 $PY -c "
import h5py, numpy as np
w = h5py.File('$W/dem.h5')['particles/trajectory/angular_velocity/value'][-1]
rows = [l.split() for l in open('dem.xyz').read().splitlines()[-40:]]
head = open('dem.xyz').read().splitlines()[1]
props = head.split('Properties=')[1].split()[0].split(':')
names = props[0::3]; widths = [int(x) for x in props[2::3]]
col = {}; c = 0
for n, k in zip(names, widths): col[n] = c; c += k
got = np.array([[float(r[col['angular_velocity_' + a]]) for a in 'xyz'] for r in rows])
assert np.array_equal(got, w) and np.abs(w).max() > 0
print('ok')"
  assert_output ok
}

@test "MDAnalysis 2.4 loads our files (.h5md, convert_units=False: reduced units), observables aligned with the frames" {
  mda_available
  run -0 --separate-stderr $PY - "$W/aqs.h5" "$W/dem.h5" <<'PY'
import sys, os, shutil, warnings, h5py, numpy as np
warnings.simplefilter("ignore")
import MDAnalysis as mda
for path in sys.argv[1:]:
    f = h5py.File(path, "r")
    g = f["particles/trajectory"]
    steps = g["position/step"][:]
    n = len(g["diameter"])
    copy = os.path.basename(path) + "md"          # x.h5 -> x.h5md: MDAnalysis picks its reader by extension
    shutil.copy(path, copy)
    # The README's line: no unit labels, so convert_units=False; MDAnalysis 2.4's minimal
    # topology passes that option on to a function that does not take it, so n_atoms is given.
    u = mda.Universe(copy, n_atoms=n, convert_units=False)
    v = mda.Universe.empty(n, trajectory=True)
    v.load_new(path, format="H5MD", convert_units=False)
    assert len(u.trajectory) == len(steps) == len(v.trajectory) >= 2
    assert u.trajectory.units == {"time": None, "length": None, "velocity": None, "force": None}
    try:                                          # with default settings it refuses: no silent Angstrom
        mda.Universe(copy, n_atoms=n)
        raise AssertionError("MDAnalysis read a file without units as Angstrom and ps")
    except ValueError as e:
        assert "units" in str(e)
    for k, ts in enumerate(u.trajectory):
        assert ts.data["step"] == steps[k]
        assert ts.time == g["position/time"][k]
        assert np.allclose(ts.positions, g["position/value"][k], rtol=0, atol=1e-5)  # float32 in MDAnalysis
        e = g["box/edges/value"][k]
        assert np.allclose(ts.dimensions[:3], np.linalg.norm(e, axis=1), rtol=1e-6)
        assert ts.data["shear_strain"] == g["box/shear_strain/value"][k]
        # every observable MDAnalysis shows is the value recorded at this frame's step
        for name in f["observables"]:
            if name == "shear_strain":
                continue
            s = f["series/" + name]
            row = np.nonzero(s["step"][:] == steps[k])[0][-1]
            assert np.array_equal(ts.data[name], s["value"][row]), (path, name, k)
    names = set(f["observables"]) - {"shear_strain"}
    assert len(names) >= 10, names     # the series of both tools are recorded at the frames' steps
print("ok")
PY
  assert_output ok
}

@test "a flipped byte inside a dataset's data is refused (exit 65, file named), not read as other numbers" {
  cp "$W/aqs.h5" bad.h5
  run -0 $PY - <<'PY'
import h5py
with h5py.File("bad.h5", "r") as f:
    ds = f["particles/trajectory/position/value"]
    assert ds.fletcher32 and ds.chunks is not None
    info = ds.id.get_chunk_info(0)
    offset = info.byte_offset + info.size // 2        # middle of the data, not the checksum
data = bytearray(open("bad.h5", "rb").read())
data[offset] ^= 0x10
open("bad.h5", "wb").write(bytes(data))
print("flipped")
PY
  for tool in "sj-convert --info" "fabric --tol 1e-5" "gofr"; do
    run -65 --separate-stderr $tool bad.h5
    assert_one_line_error "${tool%% *}" bad.h5
    [[ $stderr == *"Fletcher32 checksum"* ]] || { echo "$stderr"; false; }
  done
  # and through a pipe
  run -65 --separate-stderr bash -c "cat bad.h5 | sj-convert --info -"
  [[ $stderr == *"<stdin>"*"Fletcher32"* ]]
}

@test "every array of every tool's output is checksummed" {
  gen-hs -n 30 --phi 0.3 --sweeps 5 --equil-sweeps 5 -o mc.h5 2>/dev/null
  ls-compress --phi 0.45 mc.h5 -o ls.h5 2>/dev/null
  for f in mc.h5 ls.h5 "$W/aqs.h5" "$W/dem.h5"; do
    run -0 h5 "$f" "
bad = []
def look(name, o):
    if isinstance(o, h5py.Dataset) and o.shape and o.size and not o.fletcher32: bad.append(name)
f.visititems(look)
print(bad)"
    assert_output "[]"
  done
}

@test "files written by 0.1 (series in /observables, three angular velocity scalars) still read the same" {
  for name in aqs dem; do
    old="$REPO/tests/data/legacy-0.1-$name.h5"
    sj-convert "$old" -o new.h5 2>/dev/null
    run -0 $PY - "$old" new.h5 <<'PY'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
pa, pb = a["particles/all"], b["particles/trajectory"]   # 0.1 wrote /particles/all
assert np.array_equal(pa["position/value"][:], pb["position/value"][:])
assert np.array_equal(pa["box/edges/value"][:], pb["box/edges/value"][:])
assert np.array_equal(pa["diameter"][:], pb["diameter"][:])
for k in a["observables"]:                       # 0.1: the full series were in /observables
    for part in ("step", "time", "value"):
        assert np.array_equal(a["observables"][k][part][:], b["series"][k][part][:]), (k, part)
if "angular_velocity_x" in pa:
    w = np.stack([pa["angular_velocity_" + c]["value"][:] for c in "xyz"], axis=-1)
    assert np.array_equal(w, pb["angular_velocity/value"][:]) and np.abs(w).max() > 0
if "connectivity" in a:
    assert np.array_equal(a["connectivity/contacts"][:], b["connectivity/contacts"][:])
print("ok")
PY
    assert_output ok
  done
}

@test "fuzz: 60 random single-bit flips of a file never give fabric a different answer with exit 0" {
  cp "$W/aqs.h5" flip.h5
  ref=$(fabric --tol 1e-5 flip.h5 2>/dev/null)
  run -0 $PY - "$W/aqs.h5" "$ref" <<'PY'
import random, subprocess, sys
data, ref = open(sys.argv[1], "rb").read(), sys.argv[2] + "\n"
rng = random.Random(12)
silent, refused = [], 0
for k in range(60):
    b = bytearray(data)
    pos = rng.randrange(len(b))
    b[pos] ^= 1 << rng.randrange(8)
    open("flip.h5", "wb").write(b)
    r = subprocess.run(["timeout", "20", "fabric", "--tol", "1e-5", "flip.h5"], capture_output=True, text=True)
    if r.returncode == 0 and r.stdout != ref:
        silent.append(pos)
    refused += r.returncode == 65
print(silent, refused > 0)
PY
  assert_output "[] True"
}
