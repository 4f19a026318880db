#!/usr/bin/env bats
# Issue 29.3: one meaning per option name across all tools. tests/option_meanings.py reads
# every tool's --help and, for each option name two or more tools declare, compares the
# metavariable, the kind of default and (for the options of its table) the meaning the
# description states; a conflict is one line naming both tools.

bats_require_minimum_version 1.5.0
setup() { load helpers; }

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

# The conflicts found when the checker was written (2026-12-23) are listed, one per line, in
# tests/option-conflicts-open.txt: --compress (gen-hs HOW, dem-friction TOL), --record-every
# (aqs-shear steps, the DEM tools time), --tol (required in fabric, percolate and force-balance,
# 1e-5 in aqs-shear). (force-balance's --contacts FROM became --contacts-from, its --tol lost
# its default: two of the first eight, fixed.) They are issue
# 29.3's open work (renames with deprecated aliases), not accepted meanings: the test fails on
# any conflict not in the file, and on any line of the file that no longer occurs (a fixed
# conflict must leave the list), so the list can only shrink.
@test "issue 29.3: every option name the tools share has one metavariable, kind of default and meaning" {
  run $PY "$REPO/tests/option_meanings.py"
  [[ ${lines[-1]} =~ ^([0-9]+)\ options\ shared\ by\ ([0-9]+)\ tools,\ ([0-9]+)\ conflicts$ ]]
  (( BASH_REMATCH[1] > 20 && BASH_REMATCH[2] == $(all_tools | wc -l) ))
  diff <(printf '%s\n' "${lines[@]}" | grep -v '^allowed: ' | grep -v ' options shared by ' | sort) \
       <(sort "$REPO/tests/option-conflicts-open.txt") || {
    echo "conflicts differ from tests/option-conflicts-open.txt (<: found now, >: listed)"; false; }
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
