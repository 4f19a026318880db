#!/usr/bin/env bats
# Issue 12: no silent wrong result, no crash. Extreme options are refused up front with the
# option and the numbers; unfinished states are refused unless --allow-incomplete; side
# outputs are committed with the main output; impossible geometry is refused by every tool
# through one shared check; -o never overwrites an input and an unwritable -o fails before
# the run.

bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export FIX="$BATS_FILE_TMPDIR/fix"
  make_fixtures "$FIX"
  gen-hs -n 64 --phi 0.45 --equil-sweeps 50 --sweeps 0 --seed 5 --reproducible -o "$FIX/hs045.h5" 2>/dev/null
  # An unfinished aqs-shear state: the first step cannot converge in 3 iterations.
  random_centres_xyz 64 0.66 7 "$FIX/random066.xyz"
  aqs-shear --strain 0 --ftol 1e-13 --reproducible "$FIX/random066.xyz" -o "$FIX/jammed066.h5" 2>/dev/null
  aqs-shear --dgamma 1e-4 --strain 1e-3 --ftol 1e-13 --max-iterations 3 "$FIX/jammed066.h5" -o "$FIX/part.h5" \
    2>/dev/null || true
}
setup() {
  load helpers
  cd "$BATS_TEST_TMPDIR"
}

@test "issue 12.1: freevol --per-decade 1e9 is refused with the bin count, not a crash" {
  run -2 --separate-stderr t freevol --per-decade 1000000000 "$FIX/hs045.h5" -o x.csv
  assert_one_line_error freevol "--per-decade 1000000000"
  [[ $stderr == *"2.7e+10 bins"* ]]
  assert_no_output x.csv
  run -2 --separate-stderr t gofr --dr 1e-12 "$FIX/hs045.h5" -o g.csv
  assert_one_line_error gofr "--dr 1e-12"
  run -2 --separate-stderr t gofr --log-bins --per-decade 1000000000 "$FIX/hs045.h5" -o g.csv
  assert_one_line_error gofr "--per-decade 1e+09"
  assert_no_output g.csv
}

@test "issue 12.2 and 12.8: aqs-shear refuses step counts it cannot run, with the numbers" {
  for strain in 1e15 1e12; do
    run -2 --separate-stderr t aqs-shear --strain $strain "$FIX/jammed066.h5" -o o.h5
    assert_one_line_error aqs-shear "--strain"
    [[ $stderr == *"steps: more than 1e+09"* ]] || { echo "$stderr"; return 1; }
    assert_no_output o.h5
  done
  run -2 --separate-stderr t aqs-shear --strain 1e-6 "$FIX/jammed066.h5" -o o.h5
  assert_one_line_error aqs-shear "less than half a --dgamma step"
  run -2 --separate-stderr t aqs-shear --record-every-steps 1.5 --strain 1e-3 --dgamma 1e-4 "$FIX/jammed066.h5" -o o.h5
  assert_one_line_error aqs-shear "--record-every-steps: '1.5' is not an integer"
  run -2 --separate-stderr t dem-friction --time 1e12 "$FIX/jammed066.h5" -o o.h5
  assert_one_line_error dem-friction "--time 1e+12"
  [[ $stderr == *"above --max-steps 1e+07"* ]]
  assert_no_output o.h5
}

@test "issue 12.7 and 12.8: gen-hs -n beyond memory and an extxyz count beyond the file are refused at once" {
  for n in 100000000 9223372036854775807; do
    SECONDS=0
    run -2 --separate-stderr t gen-hs -n $n --phi 0.5 -o o.h5
    assert_one_line_error gen-hs "-n $n needs about"
    [[ $stderr == *"GB of memory (1.3e+03 bytes a sphere), more than this machine's"* ]] || { echo "$stderr"; return 1; }
    (( SECONDS < 10 ))  # refused up front, not after allocating
    assert_no_output o.h5
  done
  run -2 --separate-stderr t gen-hs -n 2000 --phi 0.45 --sweeps 1000000000 -o o.h5
  assert_one_line_error gen-hs "MC moves, about 9.26 days at 400 ns a move"
  printf '1000000000\nLattice="4 0 0 0 4 0 0 0 4" Properties=species:S:1:pos:R:3\nX 0 0 0\n' > big.xyz
  run -65 --separate-stderr t fabric --tol 0.05 big.xyz
  assert_one_line_error fabric "big.xyz: line 1: the particle count 1000000000 cannot be right"
}

@test "issue 12.3: side outputs are committed with the main output; a failure keeps existing files" {
  run -73 --separate-stderr t freevol --table t.csv "$FIX/hs045.h5" -o nodir/x.h5
  assert_one_line_error freevol "nodir/x.h5"
  [[ ! -e t.csv ]]
  # A write that fails late (a full device) leaves an existing series untouched.
  echo "old series" > s.csv
  run -74 --separate-stderr t aqs-shear --dgamma 1e-3 --strain 2e-3 "$FIX/jammed066.h5" -o /dev/full --series s.csv
  [[ $(cat s.csv) == "old series" ]]
  [[ -z $(ls s.csv.tmp.* 2>/dev/null) ]]
  run -74 --separate-stderr t freevol --table s.csv "$FIX/hs045.h5" -o /dev/full --format h5md
  [[ $(cat s.csv) == "old series" ]]
  # And succeeds as one unit.
  run -0 --separate-stderr t freevol --table t.csv "$FIX/hs045.h5" -o x.h5
  [[ -s t.csv && -s x.h5 ]]
  check --csv t.csv "len(csv) > 10" "np.isfinite(csv['density']).all()"
}

@test "issue 12.3: ls-compress --trace is committed with the packing; a write error is exit 74" {
  jam="ls-compress --rate 0.1 --max-pressure 1e3 --reproducible $FIX/hs045.h5"
  # A full device: exit 74 naming it, and the packing is not left either.
  run -74 --separate-stderr t $jam -o o.h5 --trace /dev/full
  [[ $(printf '%s\n' "$stderr" | tail -n 1) == "ls-compress: error: /dev/full: write failed"* ]]
  [[ $stderr != *'"status"'* ]]  # no run summary
  assert_no_output o.h5
  # The packing fails: an existing trace is kept as it was, no temporary files.
  echo "old trace" > t.csv
  run -74 --separate-stderr t $jam -o /dev/full --format h5md --trace t.csv
  [[ $(cat t.csv) == "old trace" ]]
  [[ -z $(ls t.csv.tmp.* 2>/dev/null) ]]
  # An uncreatable trace fails before the run: no summary, one line naming the path.
  run -73 --separate-stderr t $jam -o o.h5 --trace nodir/t.csv
  assert_one_line_error ls-compress "nodir/t.csv: directory nodir does not exist"
  assert_no_output o.h5
  # Success: both, the trace's last cycle at the packing's density (and a LAMMPS data file
  # stays one when written with a trace).
  run -0 --separate-stderr t $jam -o o.data --trace t.csv
  [[ $stderr == "ls-compress: pressure after "* && $stderr != *"ls-compress: ls-compress:"* ]]  # item 11: one prefix
  head -n 1 o.data | grep -q "LAMMPS data file"
  grep -q "^Atoms # sphere" o.data
  check --summary "$stderr" --csv t.csv "csv['phi'][-1] <= summary['work']['phi'] * (1 + 1e-12)" \
    "(np.diff(csv['phi']) > 0).all()" "csv['collisions'][-1] <= summary['work']['collisions']"
}

@test "issue 12.4: an unfinished state is refused by every reading tool unless --allow-incomplete" {
  run -0 h5 "$FIX/part.h5" "print(json.loads(f['parameters/provenance'][()])[-1]['result']['state']['complete'])"
  assert_output False
  for cmd in "fabric --tol 1e-5 --format csv" "percolate --tol 1e-5 --format csv" "gofr --format csv" "freevol" "dem-friction --time 5" "aqs-shear --strain 0"; do
    tool=${cmd%% *}
    run -65 --separate-stderr t $cmd "$FIX/part.h5" -o out.h5
    assert_one_line_error "$tool" "$FIX/part.h5: an unfinished aqs-shear state"
    [[ $stderr == *"--allow-incomplete"* ]]
    assert_no_output out.h5
    run -0 --separate-stderr t $cmd --allow-incomplete "$FIX/part.h5" -o out.h5
    rm -f out.h5
  done
  # Also through a pipe.
  run -65 --separate-stderr bash -c "cat '$FIX/part.h5' | fabric --tol 1e-5 -"
  assert_one_line_error fabric "<stdin>: an unfinished aqs-shear state"
  # --resume is what continues it.
  run -0 --separate-stderr t aqs-shear --resume --max-iterations 200000 "$FIX/part.h5" -o done.h5
  check --h5 done.h5 "prov[-1]['result']['state']['complete'] == True"
}

@test "issue 12.4: ls-compress, sj-convert and gen-hs --from refuse an unfinished state too" {
  for cmd in "ls-compress --shrink-overlaps --rate 0.1 --max-pressure 1e3 IN" "sj-convert IN" "gen-hs --phi 0.3 --from IN"; do
    tool=${cmd%% *}
    run -65 --separate-stderr t ${cmd/IN/$FIX/part.h5} -o out.h5
    assert_one_line_error "$tool" "$FIX/part.h5: an unfinished aqs-shear state"
    [[ $stderr == *"--allow-incomplete"* ]]
    assert_no_output out.h5
    run -65 --separate-stderr bash -c "cat '$FIX/part.h5' | ${cmd/IN/-} -o out.h5"
    assert_one_line_error "$tool" "<stdin>: an unfinished aqs-shear state"
    assert_no_output out.h5
    run --separate-stderr t ${cmd/IN/$FIX/part.h5} --allow-incomplete -o out.h5
    if [[ $tool == gen-hs ]]; then  # accepted as unfinished; refused as a soft packing with overlaps
      (( status == 65 )) && [[ $stderr == *"overlap"* && $stderr != *"unfinished"* ]] || { echo "$stderr"; return 1; }
      continue
    fi
    (( status == 0 )) || { echo "$cmd: exit $status: $stderr"; return 1; }
    check --h5 out.h5 "len(h5['particles/trajectory/diameter']) == 64"
    rm -f out.h5
  done
  # --info describes it, and says it is unfinished (stdout and a warning naming the file).
  run -0 --separate-stderr t sj-convert --info "$FIX/part.h5"
  [[ $stderr == *"sj-convert: warning: $FIX/part.h5: an unfinished aqs-shear state"* ]]
  run -0 $PY -c "import json, sys; s = json.loads(sys.argv[1])['state']; print(s['complete'], s['unfinished'][:29])" "$output"
  assert_output "False an unfinished aqs-shear state"
}

lattice() { echo "Lattice=\"$1 0 0 0 $2 0 0 0 $3\" Properties=species:S:1:pos:R:3:radius:R:1"; }

@test "issue 12.6: impossible geometry is refused by every tool through one check" {
  # A box 0.9 wide for spheres of diameter 1 (fabric reported Z = 52 there).
  printf '2\n%s\nX 0.1 0.1 0.1 0.5\nX 2 2 0.5 0.5\n' "$(lattice 4 4 0.9)" > thin.xyz
  # A coordinate of 1e17 in a box of 4.
  printf '2\n%s\nX 0.1 0.1 0.1 0.5\nX 1e17 2 2 0.5\n' "$(lattice 4 4 4)" > far.xyz
  for tool in $(all_tools); do
    [[ $tool == gen-hs ]] && continue  # reads a state only with --from, checked below
    run --separate-stderr t $(invoke_on_input "$tool" thin.xyz out.h5)
    [[ $status -eq 65 ]] || { echo "$tool thin: exit $status $stderr"; return 1; }
    assert_one_line_error "$tool" "thin.xyz: frame 0: the box is 0.9 wide, not wider than the largest sphere diameter 1"
    run --separate-stderr t $(invoke_on_input "$tool" far.xyz out.h5)
    [[ $status -eq 65 ]] || { echo "$tool far: exit $status $stderr"; return 1; }
    assert_one_line_error "$tool" "far.xyz: frame 0: particle 1 is 2.5e+16 box lengths from the box"
    assert_no_output out.h5
  done
}

@test "issue 12.6: an H5MD frame with other diameters or other particles is refused, naming the frame" {
  # Two frames of 3 spheres, time-dependent diameter and id elements (H5MD allows both).
  two_frames() {  # FILE DIAMETERS_OF_FRAME_1 IDS_OF_FRAME_1
    $PY - "$@" <<'PYEOF'
import sys, h5py, numpy as np
path, d1, id1 = sys.argv[1], [float(x) for x in sys.argv[2].split(",")], [int(x) for x in sys.argv[3].split(",")]
with h5py.File(path, "w") as f:
    a = f.create_group("particles/trajectory")
    x = np.array([[1, 1, 1], [3, 3, 3], [1, 3, 1]], float)
    for name, value in [("position", np.stack([x, x + 0.1])), ("diameter", np.array([[1, 1, 1.2], d1])),
                        ("id", np.array([[0, 1, 2], id1]))]:
        g = a.create_group(name)
        g["value"], g["step"], g["time"] = value, np.array([0, 10]), np.array([0.0, 1.0])
    b = a.create_group("box")
    b.attrs["dimension"], b.attrs["boundary"] = 3, np.array([b"periodic"] * 3)
    b["edges"] = np.diag([5.0, 5.0, 5.0])
    f["connectivity"] = np.arange(3)  # a dataset where we look for a group: nothing below it
PYEOF
  }
  two_frames same.h5 1,1,1.2 0,1,2
  run -0 --separate-stderr t sj-convert --info same.h5
  check --summary "$stderr" "summary['work']['frames'] == 2"
  two_frames radii.h5 1,1.1,1.2 0,1,2
  for tool in fabric sj-convert; do
    run -65 --separate-stderr t $(invoke_on_input $tool radii.h5 out.csv)
    assert_one_line_error $tool "radii.h5: frame 1 has other diameters than frame 0"
    assert_no_output out.csv
  done
  two_frames ids.h5 1,1,1.2 0,1,-1
  run -65 --separate-stderr t fabric --tol 1e-5 ids.h5
  assert_one_line_error fabric "ids.h5: frame 1 has other particles (/particles/trajectory/id) than frame 0"
}

@test "issue 12.6: unwrapped coordinates 128 box lengths out give the same answer as wrapped ones" {
  sj-convert "$FIX/hs045.h5" -o wrapped.xyz 2>/dev/null
  $PY - <<'PYEOF'
import ase.io
a = ase.io.read("wrapped.xyz")
p = a.get_positions(); p[5] += 128 * a.cell[0]; p[9] -= 128 * a.cell[2]
a.set_positions(p)
ase.io.write("unwrapped.xyz", a, format="extxyz")
PYEOF
  run -0 --separate-stderr t fabric --tol 0.05 --format json wrapped.xyz -o w.json
  run -0 --separate-stderr t fabric --tol 0.05 --format json unwrapped.xyz -o u.json
  check --json w.json "js['mean']['Z']['mean'] > 0"
  run -0 $PY -c "import json; a, b = (json.load(open(f))['mean'] for f in ['w.json', 'u.json']); print(abs(a['Z']['mean'] - b['Z']['mean']) < 1e-12, abs(a['Q6']['mean'] - b['Q6']['mean']) < 1e-9)"
  assert_output "True True"
}

@test "issue 12.7: a tolerance far beyond contact names --tol and the numbers" {
  run -2 --separate-stderr t fabric --tol 1e6 "$FIX/hs045.h5" -o f.csv
  assert_one_line_error fabric "--tol 1e+06"
  [[ $stderr == *"pairs (at most 5e+07)"* ]]
  run -2 --separate-stderr t percolate --tol 1e6 "$FIX/hs045.h5" -o p.csv
  assert_one_line_error percolate "--tol 1e+06"
}

@test "issue 12.9: -o equal to an input is refused and the input is kept; an unwritable -o fails first" {
  cp "$FIX/hs045.h5" in.h5
  sum=$(md5sum < in.h5)
  for cmd in "fabric --tol 1e-5" "percolate --tol 1e-5" "gofr" "freevol" "sj-convert" "dem-friction --time 5"; do
    tool=${cmd%% *}
    run -2 --separate-stderr t $cmd in.h5 -o in.h5
    assert_one_line_error "$tool" "--output in.h5 is also an input"
    [[ $(md5sum < in.h5) == "$sum" ]]
    run -2 --separate-stderr t $cmd in.h5 -o ./in.h5
    assert_one_line_error "$tool" "is also an input"
  done
  run -2 --separate-stderr t freevol in.h5 --table in.h5 -o x.h5
  assert_one_line_error freevol "--table in.h5 is also an input"
  [[ $(md5sum < in.h5) == "$sum" ]]
  # An unwritable output fails before the work: no summary line, one error naming the path.
  run -73 --separate-stderr t aqs-shear --strain 0.5 --dgamma 1e-4 "$FIX/jammed066.h5" -o nodir/x.h5
  assert_one_line_error aqs-shear "nodir/x.h5: directory nodir does not exist"
  run -73 --separate-stderr t aqs-shear --strain 0.5 --dgamma 1e-4 "$FIX/jammed066.h5" -o o.h5 --series nodir/s.csv
  assert_one_line_error aqs-shear "nodir/s.csv"
}

@test "issue 12.11: one file given twice is refused; coincident particles are named" {
  run -2 --separate-stderr t fabric --tol 1e-5 "$FIX/hs045.h5" "$FIX/hs045.h5"
  assert_one_line_error fabric "is the same file as"
  printf '3\n%s\nX 1 1 1 0.5\nX 1 1 1 0.5\nX 2.5 2.5 2.5 0.5\n' "$(lattice 4 4 4)" > same.xyz
  run -65 --separate-stderr t aqs-shear --strain 0 same.xyz -o o.h5
  assert_one_line_error aqs-shear "same.xyz: particles 0 and 1 are at the same place"
  run -65 --separate-stderr t dem-friction --time 5 same.xyz -o o.h5
  assert_one_line_error dem-friction "are at the same place"
  run -65 --separate-stderr t freevol same.xyz -o o.csv
  assert_one_line_error freevol "two sphere centres are at the same place"
  [[ $stderr != *"--diameter-scale"* ]]
}

@test "issue 12.11: temporary files of a killed writer are removed by the next write" {
  : > out.csv.tmp.4194303.AbC123   # pid 4194303: no such process
  sleep 1000 & live=$!
  : > "out.csv.tmp.$live.XyZ789"     # a live writer's: left alone
  run -0 --separate-stderr t gofr "$FIX/hs045.h5" -o out.csv
  [[ ! -e out.csv.tmp.4194303.AbC123 ]]
  [[ -e out.csv.tmp.$live.XyZ789 ]]
  kill $live
  [[ -s out.csv ]]
}

# Issue 30.1: 64 unit spheres in a box 400 wide (a 4 KB file), and one sphere of diameter 1
# with 63 of 1e-6 in a box of 5: before, the cell grids grew as (box / cutoff)^3 (fabric 12 GB
# and killed at 60 s; aqs-shear 15 GB). Each tool now finishes in well under a second of CPU
# and 200 MB of peak resident memory (getrusage), its memory O(N) whatever the box.
hostile_xyz() {  # FILE BOX D_BIG D_SMALL: 64 spheres, the first of D_BIG, the rest D_SMALL
  $PY - "$@" <<'PY'
import sys, numpy as np
path, L, d0, d1 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
rng = np.random.default_rng(3)
d = np.array([d0] + [d1] * 63)
pos = []
while len(pos) < 64:
    p = rng.uniform(0, L, 3); k = len(pos)
    if all(np.linalg.norm((p - q + L / 2) % L - L / 2) > (d[k] + d[j]) / 2 + 1e-3 for j, q in enumerate(pos)):
        pos.append(p)
with open(path, "w") as f:
    f.write('64\nLattice="%r 0 0 0 %r 0 0 0 %r" Properties=species:S:1:pos:R:3:radius:R:1 pbc="T T T"\n' % (L, L, L))
    for p, di in zip(pos, d):
        f.write("A %r %r %r %r\n" % (p[0], p[1], p[2], di / 2))
PY
}

# Runs a command (its output thrown away) and prints "EXIT CPU_SECONDS PEAK_RSS_MB" (the
# child's user + system time and its peak resident set, from getrusage).
cost_of() {
  $PY -c '
import resource, subprocess, sys
r = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
u = resource.getrusage(resource.RUSAGE_CHILDREN)
print(r.returncode, "%.3f" % (u.ru_utime + u.ru_stime), u.ru_maxrss // 1024)' "$@"
}

@test "issue 30.1: a dilute box 400 wide and a size ratio of 1e6 cost each tool under 1 s of CPU and 200 MB" {
  hostile_xyz dilute.xyz 400 1 1
  hostile_xyz ratio.xyz 5 1 1e-6
  hostile_xyz wide.xyz 4000 1 1   # was exit 70, out of memory
  for f in dilute.xyz wide.xyz ratio.xyz; do
    for cmd in "fabric --tol 1e-5" "percolate --tol 1e-5" "aqs-shear --strain 0" "freevol" "dem-friction --time 20" \
               "ls-compress" "force-balance --tol 1e-5" "sj-convert --format h5md"; do
      read -r rc cpu mb < <(cost_of timeout 20 $cmd $f -o out.$$)
      echo "$cmd $f: exit $rc, $cpu s CPU, $mb MB"
      [ "$rc" -eq 0 ]
      (( mb < 200 ))
      $PY -c "import sys; sys.exit(not float('$cpu') < 1.0)"
      rm -f out.$$
    done
  done
  # gofr is for equal spheres: the ratio file is refused as a data error, at once.
  read -r rc cpu mb < <(cost_of timeout 20 gofr ratio.xyz -o g.csv)
  [ "$rc" -eq 65 ] && (( mb < 200 ))
  read -r rc cpu mb < <(cost_of timeout 20 gofr dilute.xyz -o g.csv)
  [ "$rc" -eq 0 ] && (( mb < 200 ))
  # dem-compress grows the spheres until they jam: its time is that growth (ln(phi_J / phi) over
  # --growth-rate: 3-5 s of CPU from phi 5e-7), but its memory is still O(N). The ratio file
  # cannot jam in its box (the big sphere reaches the box first): a data error naming the file.
  read -r rc cpu mb < <(cost_of timeout 60 dem-compress --mu 1 --growth-rate 1e-3 dilute.xyz -o d.h5)
  [ "$rc" -eq 0 ] && (( mb < 200 ))
  run -65 --separate-stderr timeout 60 dem-compress --mu 1 --growth-rate 1e-3 ratio.xyz -o r.h5
  assert_one_line_error dem-compress "ratio.xyz: grown to a diameter wider than the box"
  assert_no_output r.h5
}

@test "issue 30.1: degenerate requests finish or refuse at once: gen-hs -n 1, tiny phi; dem-friction's stiff plan" {
  # One sphere has no collisions to compress by (it hung); MC can still place it.
  run -2 --separate-stderr timeout 5 gen-hs -n 1 --phi 0.46 -o one.h5
  assert_one_line_error gen-hs "-n 1 has no collisions to compress by"
  assert_no_output one.h5
  run -0 --separate-stderr timeout 5 gen-hs -n 1 --phi 0.46 --compress-method mc -o one.h5
  run -0 --separate-stderr timeout 5 gen-hs -n 2 --phi 0.46 -o two.h5
  # Tiny densities (--phi 1e-6 never finished, 1e-9 ran out of memory: the cell grid).
  for phi in 1e-6 1e-9; do
    run -0 --separate-stderr bash -c "ulimit -v 1000000; timeout 10 gen-hs -n 64 --phi $phi -o dilute.h5"
  done
  # --zeta-n 1e6 needs dt 5.7e-8: 1.75e7 steps for --time 1, refused with the numbers before any work.
  run -2 --separate-stderr timeout 10 dem-friction --zeta-n 1e6 --time 1 --record-every 0.1 "$FIX/hs045.h5" -o d.h5
  assert_one_line_error dem-friction "--time 1 needs 1.75e+07 steps of dt 5.7"
  [[ $stderr == *"above --max-steps 1e+07"* ]]
  assert_no_output d.h5
  # ... and a run with --progress says its plan first.
  run -0 --separate-stderr timeout 20 dem-friction --progress --time 5 --record-every 0.5 "$FIX/hs045.h5" -o d.h5
  [[ $stderr == *"dem-friction: plan: "*" steps of dt "* ]]
}

@test "issue 30.3: stdin that is the output, a name that says another format, the umask, long names, a signal during a write" {
  cp "$FIX/hs045.h5" w.h5
  cp w.h5 keep.h5
  # gofr -o w.h5 < w.h5 overwrote its input with CSV (stdin was not compared with the output).
  run -2 --separate-stderr gofr -o w.h5 < w.h5
  assert_one_line_error gofr "--output w.h5 is also the standard input: refusing to overwrite it"
  cmp w.h5 keep.h5
  # A CSV table into a file named .h5, an HDF5 file named .csv: refused unless --format says so.
  run -2 --separate-stderr gofr w.h5 -o g.h5
  assert_one_line_error gofr "-o g.h5 names a h5md file, but this output is csv, json"
  assert_no_output g.h5
  run -2 --separate-stderr gen-hs -n 8 --phi 0.3 -o p.csv
  assert_one_line_error gen-hs "-o p.csv names a csv file"
  run -0 --separate-stderr gofr w.h5 --format csv -o forced.h5
  run -0 --separate-stderr gofr w.h5 -o g.json
  $PY -c "import json; json.load(open('g.json'))"   # .json now means JSON (it was CSV)
  # Outputs honour the umask (always 0644 before).
  (umask 077; gen-hs -n 8 --phi 0.3 -o private.h5 2>/dev/null)
  [ "$(stat -c %a private.h5)" = 600 ]
  (umask 022; gen-hs -n 8 --phi 0.3 -o shared.h5 2>/dev/null)
  [ "$(stat -c %a shared.h5)" = 644 ]
  # Names up to the file system's limit (255): the temporary name no longer overflows it.
  long=$(printf 'a%.0s' $(seq 1 251)).h5
  run -0 --separate-stderr gen-hs -n 8 --phi 0.3 -o "$long"
  [ -s "$long" ]
  # SIGTERM while a large output is being written leaves no temporary file (1 in 6 did).
  $PY "$REPO/scripts/random_centres.py" 200000 0.3 1 big.xyz
  for k in 1 2 3; do
    sj-convert big.xyz -o out.xyz 2>/dev/null & pid=$!
    for w in $(seq 1 2000); do ls out.xyz.tmp.* >/dev/null 2>&1 && break; sleep 0.005; done
    kill -TERM $pid 2>/dev/null || true
    wait $pid || true
    [ -z "$(ls out.xyz.tmp.* 2>/dev/null)" ]
    rm -f out.xyz
  done
}
