#!/usr/bin/env bats
# LAMMPS in and out (sj-convert): data files (atom_style sphere and atomic, triclinic) and
# dumps (x / xu / xs, radius or diameter), checked against Debian's lmp both ways.
bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export W="$BATS_FILE_TMPDIR/w"
  mkdir -p "$W"
  # A sheared (triclinic) jammed state: tilt xz = 0.3 lz, with velocities from a short DEM run.
  $PY "$REPO/scripts/random_centres.py" 60 0.66 4 "$W/rc.xyz"
  aqs-shear --strain 0.3 --dgamma 0.05 "$W/rc.xyz" -o "$W/sheared.h5" 2>/dev/null
  dem-friction --mu 0.5 --time 1 --record-every 0.1 "$W/sheared.h5" -o "$W/moving.h5" 2>/dev/null
}
setup() { load helpers; cd "$BATS_TEST_TMPDIR"; }

need_lmp() { command -v lmp >/dev/null || skip "lmp is not installed (scripts/install-deps.sh --oracles)"; }

# lmp reads IN (a data file, atom_style sphere) and writes it back as a data file and three
# dumps (wrapped x with mass, unwrapped xu with diameter, scaled xs), printing its box.
lmp_round_trip() {
  cat > in.lmp <<EOF
units lj
atom_style sphere
boundary p p p
read_data $1
write_data back.data
write_dump all custom x.dump id type x y z radius mass vx vy vz modify sort id format float %.17g
write_dump all custom xu.dump id xu yu zu diameter modify sort id format float %.17g
write_dump all custom xs.dump id xs ys zs radius modify sort id format float %.17g
print "BOX \$(lx:%.17g) \$(ly:%.17g) \$(lz:%.17g) \$(xy:%.17g) \$(xz:%.17g) \$(yz:%.17g)"
EOF
  t lmp -in in.lmp -log none -screen lmp.out >/dev/null 2>&1 || { cat lmp.out; return 1; }
  grep '^BOX' lmp.out
}

@test "our triclinic state -> lammps-data -> lmp read_data/write_data/write_dump -> back: same state" {
  need_lmp
  run -0 --separate-stderr sj-convert "$W/moving.h5" --format lammps-data -o state.data
  run -0 grep -c "Atoms # sphere" state.data
  run -0 lmp_round_trip state.data
  box=$output
  # LAMMPS's box is ours: lx ly lz and the tilts as lengths.
  run -0 h5 "$W/moving.h5" "
b = f['particles/trajectory/box/edges/value'][-1]
got = [float(x) for x in '''$box'''.split()[1:]]
want = [b[0,0], b[1,1], b[2,2], b[1,0], b[2,0], b[2,1]]
assert np.allclose(got[:6], want, rtol=0, atol=1e-14), (got, want)
assert abs(b[2,0] / b[2,2] - 0.3) < 1e-3     # a triclinic box, xz ~ 0.3 lz (AQS + DEM's step)
print('ok')"
  assert_output ok
  for back in back.data x.dump xu.dump xs.dump; do
    run -0 --separate-stderr sj-convert "$back" -o "$back.h5"
    run -0 $PY - "$W/moving.h5" "$back.h5" "$back" <<'PY'
import sys, h5py, numpy as np
a, b, name = h5py.File(sys.argv[1]), h5py.File(sys.argv[2]), sys.argv[3]
pa, pb = a["particles/trajectory"], b["particles/trajectory"]
ea, eb = pa["box/edges/value"][-1], pb["box/edges/value"][-1]
assert np.allclose(ea, eb, rtol=0, atol=1e-14), (ea, eb)
# positions equal modulo the lattice (both wrapped, maybe into different images at a face)
d = pb["position/value"][-1] - pa["position/value"][-1]
s = d @ np.linalg.inv(ea)
assert np.abs(s - np.round(s)).max() < 1e-12, np.abs(s - np.round(s)).max()
assert np.allclose(pa["diameter"][:], pb["diameter"][:], rtol=1e-15, atol=0)
# the strain: from the title of our data file; from xz/lz for what LAMMPS wrote (no flip here)
assert abs(pb["box/shear_strain/value"][-1] - pa["box/shear_strain/value"][-1]) < 1e-12
if name in ("back.data", "x.dump"):
    assert np.allclose(pa["velocity/value"][-1], pb["velocity/value"][-1], rtol=0, atol=1e-15)
    assert np.abs(pa["velocity/value"][-1]).max() > 0
if name == "back.data":  # angular velocities travel in the Velocities section
    assert np.allclose(pa["angular_velocity/value"][-1], pb["angular_velocity/value"][-1], rtol=0, atol=1e-15)
print("ok")
PY
    assert_output ok
  done
  # every mass is 1 in LAMMPS (density 6 / (pi d^3) written); 60 atoms
  run -0 awk 'f && NF == 10 {print $7} /^ITEM: ATOMS/ {f = 1}' x.dump
  [[ ${#lines[@]} == 60 ]]
  run -0 $PY -c "import sys; m = [float(x) for x in sys.argv[1:]]; print(max(abs(x - 1) for x in m) < 1e-14)" ${lines[@]}
  assert_output True
}

@test "lmp's atom_style atomic data file (triclinic lattice): read with a warning that d = 1 was taken" {
  need_lmp
  cat > in.lmp <<'EOF'
units lj
atom_style atomic
lattice fcc 1.2
region r prism 0 3 0 3 0 3 0.5 0.25 0 units lattice
create_box 1 r
create_atoms 1 box
mass 1 1.0
write_data atomic.data
EOF
  t lmp -in in.lmp -log none -screen none
  run -0 --separate-stderr sj-convert atomic.data -o atomic.h5
  [[ $stderr == *"warning: no diameters in atomic.data (atom_style atomic): every diameter taken as 1"* ]] || { echo "$stderr"; false; }
  run -0 h5 atomic.h5 "
e = f['particles/trajectory/box/edges/value'][-1]
a = (4 / 1.2) ** (1 / 3)                              # fcc lattice constant at density 1.2
print(len(f['particles/trajectory/diameter']), np.allclose(e, [[3*a,0,0],[0.5*a,3*a,0],[0.25*a,0,3*a]], atol=1e-12), set(f['particles/trajectory/diameter'][:]))"
  assert_output "108 True {1.0}"
}

@test "dumps: shuffled ids, image flags, several snapshots; a dump without radius warns" {
  # Two snapshots of 3 atoms in a triclinic box (bounds are the bounding box of the cell).
  snapshot() {  # STEP, then the atom lines "id x y z ix iy iz radius"
    printf 'ITEM: TIMESTEP\n%s\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS xy xz yz pp pp pp\n' "$1"
    printf -- '-1 10 1\n0 8 -2\n0 6 0\nITEM: ATOMS id x y z ix iy iz radius\n'
    shift
    printf '%s\n' "$@"
  }
  { snapshot 100 "3 1.5 2 3 0 0 0 0.5" "1 0.5 1 1 1 0 0 0.5" "2 4 4 4 0 -1 0 0.6"
    snapshot 200 "1 0.75 1 1 0 0 0 0.5" "2 4 4 4 0 0 0 0.6" "3 1.5 2 3 0 0 0 0.5"; } > two.dump
  run -0 --separate-stderr sj-convert --info two.dump
  run -0 $PY -c "
import json, sys
d = json.loads('''$output''')
b = d['box']
# lines: xlo_bound xhi_bound xy / ylo_bound yhi_bound xz / zlo_bound zhi_bound yz; xy = 1, xz = -2:
# xlo = -1 - min(0, xy, xz, xy + xz) = 1, xhi = 10 - max(0, xy, xz, xy + xz) = 9
assert (b['lx'], b['ly'], b['lz'], b['xy'], b['xz'], b['yz']) == (8, 8, 6, 1, -2, 0), b
assert d['frames'] == 2 and d['n'] == 3
print('ok')"
  assert_output ok
  sj-convert two.dump -o two.xyz 2>/dev/null
  run -0 $PY - <<'PY'
import ase.io, numpy as np
frames = ase.io.read("two.xyz", index=":")
assert len(frames) == 2
cell = frames[0].cell[:]
origin = np.array([1.0, 0.0, 0.0])
want = np.array([[0.5, 1, 1], [4, 4, 4], [1.5, 2, 3]]) - origin   # sorted by id
got = frames[0].positions
s = (got - want) @ np.linalg.inv(cell)       # equal up to lattice vectors (image flags)
assert np.abs(s - np.round(s)).max() < 1e-12
assert np.allclose(frames[0].arrays["radius"], [0.5, 0.6, 0.5])
want[0, 0] = 0.75 - origin[0]                   # atom 1 moved in the second snapshot
s = (frames[1].positions - want) @ np.linalg.inv(cell)
assert np.abs(s - np.round(s)).max() < 1e-12
print("ok")
PY
  assert_output ok
  sed 's/ radius$//; s/ 0\.[56]$//' two.dump > norad.dump
  run -0 --separate-stderr sj-convert --info norad.dump
  [[ $stderr == *"warning: no radius or diameter column in norad.dump: every diameter taken as 1"* ]]
}

@test "LAMMPS input errors: one line naming the file; formats told apart by their first bytes" {
  printf 'title\n\n3 atoms\n0 4 xlo xhi\n0 4 ylo yhi\n0 4 zlo zhi\n\nAtoms # full\n\n1 1 1 0 1 1 1\n' > full.data
  run -65 --separate-stderr sj-convert --info full.data
  assert_one_line_error sj-convert "full.data"
  [[ $stderr == *"atom_style 'full' is not supported"* ]]
  printf 'title\n\n2 atoms\n0 4 xlo xhi\n0 4 ylo yhi\n0 4 zlo zhi\n\nAtoms # sphere\n\n1 1 1 1.9 1 1 1\n' > short.data
  run -65 --separate-stderr sj-convert --info short.data
  [[ $stderr == *"short.data: the Atoms section has 1 lines for 2 atoms"* ]]
  printf 'ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 4\n0 4\n0 4\nITEM: ATOMS id x y z\n1 1 1 1\n' > cut.dump
  run -65 --separate-stderr sj-convert --info - < cut.dump
  [[ $stderr == *"<stdin>"*"truncated"* ]]
  # the same bytes through stdin as by name: detection never looks at the name
  sj-convert "$W/sheared.h5" --format lammps-data -o - > piped 2>/dev/null
  run -0 bash -c "sj-convert --info - < piped 2>/dev/null | $PY -c 'import json,sys; print(json.load(sys.stdin)[\"n\"])'"
  assert_output 60
}

@test "issue 29.5: a dump whose positions carry too few digits for the contact tolerance is named in a warning" {
  # LAMMPS's default dump format (%g: six significant digits) leaves 1e-4 in a box of 10: a
  # contact at tol 1e-5 cannot be resolved. %.17g keeps them; the warning says how to write them.
  make_dump() {  # FILE FORMAT: eight spheres in a box of 12.5, positions written with FORMAT
    $PY - "$@" <<'PY'
import sys
path, fmt = sys.argv[1], sys.argv[2]
x = [(1.2345678901234567, 2.0, 3.0), (2.2345778901234567, 2.0, 3.0)]   # gap 1e-5 at d = 1
x += [(1.0 + 1.4142135623730951 * k, 5.0 + 1.7320508075688772 * k, 9.0) for k in range(6)]
with open(path, "w") as f:
    f.write("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n%d\nITEM: BOX BOUNDS pp pp pp\n" % len(x))
    f.write("0 12.5\n0 12.5\n0 12.5\nITEM: ATOMS id x y z diameter\n")
    for i, p in enumerate(x):
        f.write("%d %s %s %s 1\n" % (i + 1, fmt % p[0], fmt % p[1], fmt % p[2]))
PY
  }
  make_dump coarse.dump '%g'
  make_dump fine.dump '%.17g'
  run -0 --separate-stderr sj-convert coarse.dump -o coarse.h5
  [[ $stderr == *"positions in coarse.dump carry only 0.0001 (6 significant digits)"*"dump_modify format float %.17g"* ]] || { echo "$stderr"; false; }
  # Two spheres with short coordinates ("0.5") say nothing of the writer's precision: no warning.
  printf 'ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 4\n0 4\n0 4\nITEM: ATOMS id x y z diameter\n1 0.5 0.5 0.5 1\n2 2.5 0.5 0.5 1\n' > two.dump
  run -0 --separate-stderr sj-convert two.dump -o two.h5
  [[ $stderr != *"carry only"* ]] || { echo "$stderr"; false; }
  run -0 --separate-stderr sj-convert fine.dump -o fine.h5
  [[ $stderr != *"carry only"* ]] || { echo "$stderr"; false; }
  # The same from lmp itself, when it is here: its default format is the coarse one.
  command -v lmp >/dev/null || return 0
  sj-convert fine.h5 --format lammps-data -o two.data 2>/dev/null
  printf 'units lj\natom_style sphere\nboundary p p p\nread_data two.data\nwrite_dump all custom d.dump id x y z diameter modify sort id\n' > in.lmp
  t lmp -in in.lmp -log none -screen none >/dev/null 2>&1
  run -0 --separate-stderr sj-convert d.dump -o d.h5
  [[ $stderr == *"positions in d.dump carry only"* ]] || { echo "$stderr"; false; }
}
