# Shared by every bats suite: assertions, paths, fixtures, and the table of how each tool
bats_require_minimum_version 1.5.0
# is invoked on an input file (so the common contract runs over every tool in bin/).
bats_load_library bats-support
bats_load_library bats-assert

REPO="$(cd "$(dirname "${BATS_TEST_FILENAME}")/.." && pwd)"
export PATH="$REPO/bin:$PATH"
PY=/usr/bin/python3   # Debian's python with h5py, numpy, ase

# Every tool we build (not the test runner or the microbenchmarks).
all_tools() { for t in "$REPO"/bin/*; do n=$(basename "$t"); [[ $n == unit-tests || $n == bench-* ]] || echo "$n"; done; }

# How TOOL reads the particle file $2, writing to $3 (when it writes files).
# Tools not listed take the input as their first argument and -o.
invoke_on_input() {
  local tool=$1 in=$2 out=$3
  case $tool in
    gen-hs) echo "gen-hs --from $in --phi 0.3 -o $out" ;;
    # tol has no default (issue 5); the tables' format said, since the harness names every output .h5
    fabric|percolate) echo "$tool --tol 1e-5 --format csv $in -o $out" ;;
    force-balance) echo "force-balance --tol 1e-5 $in -o $out" ;;   # geometric contacts: tol required
    gofr) echo "gofr --format csv $in -o $out" ;;
    *) echo "$tool $in -o $out" ;;
  esac
}

# Assert: Snakemake's job table in $output (snakemake -n) has exactly COUNT jobs of rule RULE:
# the row whose first column is RULE, not a regex (which "fabric +3" also passes on
# "iso_fabric  3" or "fabric  37").
assert_jobs() {
  local rule=$1 count=$2 got
  got=$(awk -v r="$rule" '$1 == r && $2 ~ /^[0-9]+$/ { print $2; exit }' <<< "$output")
  [[ $got == "$count" ]] || { echo "rule $rule: expected $count jobs, the job table has ${got:-none}"; return 1; }
}

# Run with a timeout so a hung tool fails the test instead of hanging CI.
t() { timeout 120 "$@"; }

# Assert: stderr is exactly one line, "TOOL: error: ...", mentioning $2 (a file name).
assert_one_line_error() {
  local tool=$1 what=${2:-}
  local lines
  lines=$(printf '%s\n' "$stderr" | grep -c . || true)
  [[ $lines -eq 1 ]] || { echo "expected one stderr line, got $lines: $stderr"; return 1; }
  [[ $stderr == "$tool: error: "* ]] || { echo "stderr does not start with '$tool: error:': $stderr"; return 1; }
  if [[ -n $what ]]; then [[ $stderr == *"$what"* ]] || { echo "stderr does not name '$what': $stderr"; return 1; }; fi
}

# Assert: no file named $1, and no temporary file beside it.
assert_no_output() {
  [[ ! -e $1 ]] || { echo "output $1 exists after a failed run"; return 1; }
  local left
  left=$(ls "$(dirname "$1")" | grep -F "$(basename "$1").tmp." || true)
  [[ -z $left ]] || { echo "temporary files left: $left"; return 1; }
}

# The last stderr line as JSON, field $1 (a Python expression on d).
summary_field() { printf '%s\n' "$stderr" | tail -n 1 | $PY -c "import json,sys; d=json.loads(sys.stdin.read()); print($1)"; }

# N unit spheres at uniformly random (overlapping) centres in a cubic box at packing fraction
# PHI, as extended XYZ: the start of a soft-sphere jamming by minimisation, or a violent DEM start.
random_centres_xyz() { $PY "$REPO/scripts/random_centres.py" "$@"; }  # N PHI SEED FILE

# h5 FILE CODE: run Python CODE with f = the open HDF5 file (h5py, numpy as np, json, sys imported).
# Named checks of tool outputs (tests/check.py): --summary "$stderr", --h5 F, --csv F, --json F,
# then Python expressions over summary, h5, prov, csv, js; a failure prints both sides.
check() { $PY "$REPO/tests/check.py" "$@"; }
h5() { $PY -c "import h5py, numpy as np, json, sys; f = h5py.File('$1', 'r'); $2"; }

# Small fixtures: a valid fluid (h5 and xyz) and a zoo of bad files, made once per suite.
make_fixtures() {
  local d=$1
  mkdir -p "$d"
  [[ -f $d/fluid.h5 ]] && return 0
  gen-hs -n 64 --phi 0.30 --equil-sweeps 50 --sweeps 20 --seed 2 --reproducible -o "$d/fluid.h5" 2>/dev/null
  sj-convert "$d/fluid.h5" -o "$d/fluid.xyz" 2>/dev/null
  : > "$d/empty.h5"
  head -c 1500 "$d/fluid.h5" > "$d/truncated.h5"
  echo "this is not a particle file" > "$d/text.h5"
  $PY -c "import h5py; f=h5py.File('$d/nogroups.h5','w'); f['x']=[1,2,3]; f.close()"
  local lat='Lattice="4 0 0 0 4 0 0 0 4" Properties=species:S:1:pos:R:3'
  printf '2\n%s\nX 0 0 0\nX nan 1 1\n' "$lat" > "$d/nan.xyz"
  printf '2\n%s\nX 0 0 0\nX inf 1 1\n' "$lat" > "$d/inf.xyz"
  printf '%s\n%s\nX 0 0 0\n' "-3" "$lat" > "$d/negative.xyz"
  printf '3\n%s\nX 0 0 0\nX 1.5 1 1\n' "$lat" > "$d/short.xyz"
  printf '2\n%s\nX 1 1 1\nX 1.5 1 1\n' "$lat" > "$d/overlap.xyz"
}
