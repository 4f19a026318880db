#!/usr/bin/env bats
# Issue 29.3: one meaning per option name across all tools. tests/option_meanings.py reads
# every tool's --help and, for each option name two or more tools declare, compares the
# metavariable, the kind of default and (for the options of its table) the meaning the
# description states; a conflict is one line naming both tools.

bats_require_minimum_version 1.5.0
setup() { load helpers; cd "$BATS_TEST_TMPDIR"; }   # files the tests write stay out of the work tree

# fake_tool NAME LINE...: an executable in $BATS_TEST_TMPDIR/bin whose --help has these option lines.
fake_tool() {
  local f="$BATS_TEST_TMPDIR/bin/$1"; shift
  mkdir -p "${f%/*}"
  {
    echo '#!/bin/sh'
    echo "cat <<'HELP'"
    echo "Usage: ${f##*/} [options] [FILE]"
    echo
    echo "Options:"
    echo "  -h, --help                 print this help and exit"
    printf '%s\n' "$@"
    echo
    echo "Exit status:"
    echo "  0 ok; 2 usage error."
    echo "HELP"
  } > "$f"
  chmod +x "$f"
}

# When the checker was written (2026-12-23) it found 8 conflicts: --compress (gen-hs HOW,
# dem-friction TOL), --contacts (aqs-shear TOL, force-balance FROM), --record-every (aqs-shear
# steps, the DEM tools time), --tol (required in the analyses, 1e-5 elsewhere). Renamed:
# gen-hs --compress-method, force-balance --contacts-from, aqs-shear --record-every-steps (the
# old spellings warn: last test); force-balance's --tol lost its default; aqs-shear's keeps one
# (allow-listed in tests/option_meanings.py with the reason).
@test "issue 29.3: every option name the tools share has one metavariable, kind of default and meaning" {
  run $PY "$REPO/tests/option_meanings.py"
  assert_success  # on failure bats-assert prints the conflict lines
  [[ ${lines[-1]} =~ ^([0-9]+)\ options\ shared\ by\ ([0-9]+)\ tools,\ 0\ conflicts$ ]]
  (( BASH_REMATCH[1] > 20 && BASH_REMATCH[2] == $(all_tools | wc -l) ))
}

@test "issue 29.3: the checker fails on a shared option with two metavariables and two kinds of default" {
  fake_tool tool-a "      --tol TOL              contact tolerance beyond contact, in length units [1e-5]"
  fake_tool tool-b "      --tol R                contact tolerance beyond contact, in length units (required)"
  run -1 $PY "$REPO/tests/option_meanings.py" "$BATS_TEST_TMPDIR/bin"
  assert_line "--tol: tool-a (TOL, default 1e-5) vs tool-b (R, required): metavariable TOL vs R; a default in one, none in the other"
  assert_line "2 options shared by 2 tools, 1 conflicts"
}

@test "issue 29.3: the checker fails on a meaning the table does not allow, and passes tools that agree" {
  # The same metavariable and default, but a relative tolerance: the table says absolute.
  fake_tool tool-a "      --tol TOL              contact tolerance: r < (d_i + d_j)/2 + TOL, in length units [1e-5]"
  fake_tool tool-b "      --tol TOL              contact tolerance, relative to the mean diameter [1e-5]"
  run -1 $PY "$REPO/tests/option_meanings.py" "$BATS_TEST_TMPDIR/bin"
  assert_line --partial "--tol: tool-a (TOL, default 1e-5) vs tool-b (TOL, default 1e-5): meaning ("
  assert_line --partial "tool-b says 'relative' (relative)"
  # Agreeing tools (different default values are fine) pass; unit-tests is not a tool.
  fake_tool tool-b "      --tol TOL              contact tolerance beyond contact, in length units [2e-5]"
  printf '#!/bin/sh\nexit 3\n' > "$BATS_TEST_TMPDIR/bin/unit-tests" && chmod +x "$BATS_TEST_TMPDIR/bin/unit-tests"
  run -0 $PY "$REPO/tests/option_meanings.py" "$BATS_TEST_TMPDIR/bin"
  assert_output "2 options shared by 2 tools, 0 conflicts"
}

@test "issue 29.3: renamed options keep their old spelling as a deprecated alias that warns and is not in the help" {
  # aqs-shear --record-every (steps; the DEM tools' --record-every is a time) -> --record-every-steps;
  # gen-hs --compress (a method; dem-friction's --compress is a tolerance) -> --compress-method.
  run -0 --separate-stderr bash -c "aqs-shear --help | grep -c -- '--record-every ' || true"
  assert_output 0
  run -0 --separate-stderr gen-hs -n 16 --phi 0.3 --compress mc --equil-sweeps 10 --sweeps 0 --seed 1 -o old.h5
  [[ ${stderr%%$'\n'*} == "gen-hs: warning: --compress is deprecated: use --compress-method" ]] || { echo "$stderr"; false; }
  run -0 --separate-stderr gen-hs -n 16 --phi 0.3 --compress-method mc --equil-sweeps 10 --sweeps 0 --seed 1 -o new.h5
  [[ $stderr != *deprecated* ]]
  # The same state either way.
  run -0 $PY -c "import h5py, numpy as np; a, b = h5py.File('old.h5'), h5py.File('new.h5'); print(np.array_equal(a['particles/trajectory/position/value'][...], b['particles/trajectory/position/value'][...]))"
  assert_output True
  run -0 --separate-stderr aqs-shear --record-every 2 --strain 2e-3 --dgamma 1e-3 old.h5 -o a.h5
  [[ $stderr == "aqs-shear: warning: --record-every is deprecated: use --record-every-steps"* ]] || { echo "$stderr"; false; }
}
