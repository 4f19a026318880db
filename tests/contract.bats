#!/usr/bin/env bats
# The command-line contract, enumerated over every tool in bin/: --help, --version,
# unknown options, and refusal of bad input with one line, an exit code from the table,
# and no output file.

bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export FIX="$BATS_FILE_TMPDIR/fix"
  make_fixtures "$FIX"
}
setup() { load helpers; UNWRITABLE=(); }
teardown() {
  local d
  for d in "${UNWRITABLE[@]}"; do chattr -i "$d" 2>/dev/null || true; chmod 0700 "$d" 2>/dev/null || true; done
}

# A directory that refuses new files. The tests may run as root, who ignores mode 0500 but not
# the immutable flag (chattr +i: EPERM for everyone; ext4, xfs, btrfs, tmpfs since Linux 6.0);
# mode 0500 as anyone else. lock_command prints the command; unwritable DIR applies it and
# checks that a file cannot be made there (skips where root has no immutable flag); teardown
# and unlock undo it.
lock_command() { if [[ $EUID -eq 0 ]]; then echo "chattr +i"; else echo "chmod 0500"; fi; }
unwritable() {
  UNWRITABLE+=("$1")
  $(lock_command) "$1" 2>/dev/null || skip "cannot make $1 unwritable to root here (no chattr +i)"
  ! touch "$1/.probe" 2>/dev/null || { rm -f "$1/.probe"; skip "$1 is still writable after $(lock_command)"; }
}
unlock() { chattr -i "$1" 2>/dev/null || true; chmod 0700 "$1"; }
# Everything under DIR: type and path, and a file's size (a left temporary or a replaced
# directory shows).
listing() { (cd "$1" && find . \( -type f -printf 'f %p %s\n' \) -o -printf '%y %p\n' | LC_ALL=C sort); }

@test "every tool has --help with synopsis, options, exit status and an example" {
  for tool in $(all_tools); do
    run -0 --separate-stderr t "$tool" --help
    assert_output --partial "Usage: $tool"
    assert_output --partial "Options:"
    assert_output --partial "Exit status:"
    assert_output --partial "Examples:"
  done
}

@test "every tool prints a one-line --version with its git revision" {
  for tool in $(all_tools); do
    run -0 --separate-stderr t "$tool" --version
    [[ $(printf '%s\n' "$output" | wc -l) -eq 1 ]]
    assert_output --regexp "^$tool [0-9]+\.[0-9]+\.[0-9]+ \(git [^)]+\)$"
  done
}

@test "every tool rejects an unknown option with exit 2 and one line" {
  for tool in $(all_tools); do
    run -2 --separate-stderr t "$tool" --no-such-option
    assert_one_line_error "$tool" "--no-such-option"
  done
}

# One test per kind of bad input, each over every tool that reads particle files.
bad_input() {  # $1 fixture name, $2 expected exit code, $3 text expected in the message
  local in="$FIX/$1"
  for tool in $(all_tools); do
    local out="$BATS_TEST_TMPDIR/$tool.out.h5"
    run --separate-stderr t $(invoke_on_input "$tool" "$in" "$out")
    [[ $status -eq $2 ]] || { echo "$tool on $1: exit $status, expected $2; stderr: $stderr"; return 1; }
    assert_one_line_error "$tool" "$in"
    [[ -z $3 || $stderr == *"$3"* ]] || { echo "$tool on $1: message lacks '$3': $stderr"; return 1; }
    assert_no_output "$out"
  done
}

@test "missing input file: exit 66, names the file" { bad_input missing.h5 66 "No such file"; }
@test "empty input file: exit 65" { bad_input empty.h5 65 "empty"; }
@test "truncated HDF5 file: exit 65" { bad_input truncated.h5 65 ""; }
@test "not a particle file: exit 65" { bad_input text.h5 65 "not an HDF5"; }
@test "HDF5 without H5MD groups: exit 65" { bad_input nogroups.h5 65 "/particles"; }
@test "NaN coordinates: exit 65" { bad_input nan.xyz 65 "NaN"; }
@test "infinite coordinates: exit 65" { bad_input inf.xyz 65 "infinite"; }
@test "negative particle count: exit 65" { bad_input negative.xyz 65 "positive"; }
@test "truncated extended XYZ: exit 65" { bad_input short.xyz 65 "truncated"; }

@test "negative control: a valid file passes the same harness (the harness can tell)" {
  for tool in $(all_tools); do
    local out="$BATS_TEST_TMPDIR/$tool.ok.h5"
    run --separate-stderr t $(invoke_on_input "$tool" "$FIX/fluid.h5" "$out")
    [[ $status -eq 0 ]] || { echo "$tool failed on a valid file: $stderr"; return 1; }
  done
}

@test "a directory or unwritable output gives exit 73 and no partial file" {
  # Every tool, -o an existing directory (holding a file), a path in an unwritable directory,
  # and a path under a directory that does not exist: exit 73, one line naming the path and
  # why, and nothing under place/ changed (the directory still a directory with its file, no
  # temporary PATH.tmp.PID.XXXXXX beside any of them).
  cd "$BATS_TEST_TMPDIR"
  mkdir -p place/out.h5 place/ro
  echo kept > place/out.h5/kept
  unwritable place/ro
  local before tool
  before=$(listing place)
  [[ $before == "$(printf '%s\n' 'd .' 'd ./out.h5' 'd ./ro' 'f ./out.h5/kept 5')" ]]
  for tool in $(all_tools); do
    run --separate-stderr t $(invoke_on_input "$tool" "$FIX/fluid.h5" "$PWD/place/out.h5")
    [[ $status -eq 73 ]] || { echo "$tool -o a directory: exit $status, expected 73; stderr: $stderr"; return 1; }
    assert_one_line_error "$tool" "$PWD/place/out.h5: is a directory"
    run --separate-stderr t $(invoke_on_input "$tool" "$FIX/fluid.h5" "$PWD/place/ro/out.h5")
    [[ $status -eq 73 ]] || { echo "$tool -o in an unwritable directory: exit $status, expected 73; stderr: $stderr"; return 1; }
    assert_one_line_error "$tool" "$PWD/place/ro/out.h5: directory $PWD/place/ro is not writable"
    run --separate-stderr t $(invoke_on_input "$tool" "$FIX/fluid.h5" "$PWD/place/none/out.h5")
    [[ $status -eq 73 ]] || { echo "$tool -o under a missing directory: exit $status, expected 73; stderr: $stderr"; return 1; }
    assert_one_line_error "$tool" "$PWD/place/none/out.h5: directory $PWD/place/none does not exist"
    [[ $(listing place) == "$before" ]] || { echo "$tool changed place/:"; diff <(echo "$before") <(listing place); return 1; }
  done
}

@test "issue 31.8: an output that turns into a directory or unwritable after the checks: exit 73, the temporaries removed" {
  # The checks before the work cannot see this; the write itself must fail cleanly. The input
  # comes through a FIFO, which the tool opens after checking its outputs: the writer's open
  # returns then, and the place is changed before the data goes in.
  cd "$BATS_TEST_TMPDIR"
  mkdir -p place/ro
  unwritable place/ro && unlock place/ro   # it can be locked; unlocked until the tool has checked it
  mkfifo in.fifo
  local pid rc lock
  lock=$(lock_command)
  # The temporary place/out.xyz.tmp.PID.XXXXXX is written, then the rename onto what is now a
  # directory fails ("Is a directory", the system's word: not the early check's).
  timeout 60 sj-convert in.fifo -o place/out.xyz 2> err 3>&- &
  pid=$!
  timeout 60 bash -c '{ mkdir place/out.xyz && echo kept > place/out.xyz/kept && cat "$1"; } > in.fifo' _ "$FIX/fluid.xyz"
  rc=0 && wait "$pid" || rc=$?
  stderr=$(< err)
  [[ $rc -eq 73 ]] || { echo "exit $rc, expected 73; stderr: $stderr"; return 1; }
  assert_one_line_error sj-convert "place/out.xyz: Is a directory"
  run -0 listing place
  assert_output "$(printf '%s\n' 'd .' 'd ./out.xyz' 'd ./ro' 'f ./out.xyz/kept 5')"
  # Two outputs: the table's temporary place/t.csv.tmp.PID.XXXXXX is written first, then the
  # particle file cannot be created in place/ro (locked meanwhile): neither output, nor the
  # table's temporary, is left.
  timeout 60 freevol in.fifo --table place/t.csv -o place/ro/out.h5 2> err 3>&- &
  pid=$!
  timeout 60 bash -c '{ $2 place/ro && cat "$1"; } > in.fifo' _ "$FIX/fluid.xyz" "$lock"
  rc=0 && wait "$pid" || rc=$?
  stderr=$(< err)
  [[ $rc -eq 73 ]] || { echo "exit $rc, expected 73; stderr: $stderr"; return 1; }
  assert_one_line_error freevol "place/ro/out.h5: "
  [[ $stderr == *"Operation not permitted" || $stderr == *"Permission denied" ]] || { echo "not the system's refusal: $stderr"; return 1; }
  assert_no_output place/t.csv
  assert_no_output place/ro/out.h5
  run -0 listing place
  assert_output "$(printf '%s\n' 'd .' 'd ./out.xyz' 'd ./ro' 'f ./out.xyz/kept 5')"
}

@test "a closed pipe downstream is a write error, not silent truncation" {
  run --separate-stderr bash -c "gen-hs -n 2000 --phi 0.2 --equil-sweeps 0 --sweeps 0 --format xyz | head -c 10 >/dev/null; echo \${PIPESTATUS[0]}"
  assert_output "74"
}

@test "issue 14: every option name a tool looks up is declared (a misspelt lookup fails here, not at run time)" {
  run -0 $PY "$REPO/tests/option_names.py" "$REPO"
  [[ $output =~ ^([0-9]+)\ option\ lookups\ in\ ([0-9]+)\ tools ]]
  (( BASH_REMATCH[1] > 150 && BASH_REMATCH[2] == $(ls "$REPO"/tools/*.cpp | wc -l) ))
  # A misspelt lookup in a tool, in a lib/ helper a tool calls, and a helper called without the
  # option it needs are each found, with the tool, the name and the line.
  local line
  line=$(grep -n 'cli.on("q6-local")' "$REPO/tools/fabric.cpp" | head -1 | cut -d: -f1)
  for case in "tools/fabric.cpp|cli.on(\"q6-local\")|cli.on(\"q6-locale\")|fabric: --q6-locale looked up at tools/fabric.cpp:$line" \
              "lib/aqs_run.cpp|real(\"ftol\")|real(\"ftl\")|aqs-shear: --ftl looked up at lib/aqs_run.cpp:" \
              "tools/gofr.cpp|.input_options()||gofr: --allow-incomplete looked up at lib/cli.cpp:"; do
    IFS='|' read -r file from to want <<< "$case"
    rm -rf "$BATS_TEST_TMPDIR/src" && mkdir -p "$BATS_TEST_TMPDIR/src"
    cp -r "$REPO/tools" "$REPO/lib" "$BATS_TEST_TMPDIR/src/"
    $PY - "$BATS_TEST_TMPDIR/src/$file" "$from" "$to" <<'PYEOF'
import sys
path, old, new = sys.argv[1:]
text = open(path).read()
assert old in text, (path, old)
open(path, "w").write(text.replace(old, new, 1))
PYEOF
    run -1 $PY "$REPO/tests/option_names.py" "$BATS_TEST_TMPDIR/src"
    assert_output --partial "$want"
  done
}

@test "issue 29.7: on a terminal the result comes in words first; the JSON summary stays the last line" {
  # script(1) gives the tool a terminal as stderr (and stdout: the output goes to a file).
  run -0 script -qec "fabric --tol 1e-5 --format csv '$FIX/fluid.h5' -o '$BATS_TEST_TMPDIR/f.csv'" /dev/null
  local lines
  mapfile -t lines < <(printf '%s\n' "$output" | tr '\r' '\n' | sed 's/\x1b\[K//g' | grep .)
  local n=${#lines[@]}
  (( n >= 2 ))
  [[ ${lines[n-1]} == '{"error":'*'"tool":"fabric"'* ]] || { echo "last line is not the JSON: ${lines[n-1]}"; false; }
  # The sentence: status, wall time, the work, then the results with their errors; Z is the
  # JSON's Z (to the 4 digits shown).
  [[ ${lines[n-2]} =~ ^fabric:\ ok\ in\ [0-9.e+-]+\ s:\ .*\;\ error:\ Z\ ([0-9.e+-]+) ]] || { echo "no sentence: ${lines[n-2]}"; false; }
  local z=${BASH_REMATCH[1]}
  run -0 $PY -c "import json, sys; w = json.loads(sys.argv[1])['error']['Z']['mean']; assert abs(w - $z) <= 1e-3 * abs(w), (w, $z); print('ok')" "${lines[n-1]}"
  # Not on a terminal: no sentence, the JSON alone.
  run -0 --separate-stderr fabric --tol 1e-5 --format csv "$FIX/fluid.h5" -o "$BATS_TEST_TMPDIR/g.csv"
  [[ $(printf '%s\n' "$stderr" | grep -c .) -eq 1 && $stderr == '{'* ]] || { echo "stderr: $stderr"; false; }
}
