#!/usr/bin/env bats
# Progress lines: percentage and ETA, rewritten in place on a terminal; plain lines without
# carriage returns or escape codes when forced into a file.
bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export W="$BATS_FILE_TMPDIR/w"
  mkdir -p "$W"
  $PY "$REPO/scripts/random_centres.py" 128 0.66 5 "$W/rc.xyz"
}
setup() { load helpers; cd "$BATS_TEST_TMPDIR"; }

@test "progress forced into a file: plain lines with percentage and ETA, no \\r, no escape codes" {
  run -0 --separate-stderr aqs-shear --progress --strain 0.02 --dgamma 1e-3 "$W/rc.xyz" -o out.h5
  [[ $stderr != *$'\r'* && $stderr != *$'\033'* ]]
  printf '%s\n' "$stderr" | grep -Eq '^aqs-shear: strain [0-9.e-]+  Z [0-9.]+  [0-9]+\.[0-9]%  ETA [0-9]+(s|m[0-9]{2}s|h[0-9]{2}m)$'
  # without --progress and not on a terminal: no progress at all
  run -0 --separate-stderr aqs-shear --strain 0.02 --dgamma 1e-3 "$W/rc.xyz" -o out2.h5
  [[ $stderr != *"ETA"* ]]
}

@test "progress on a terminal: one line rewritten with \\r and cleared at the end" {
  command -v script >/dev/null || skip "no script(1) (bsdutils)"
  script -qc "aqs-shear --strain 0.02 --dgamma 1e-3 '$W/rc.xyz' -o tty.h5" /dev/null > tty.txt
  grep -q $'\r''aqs-shear: strain .*%  ETA ' tty.txt
  # The line is cleared before the result in words (issue 29.7), then the JSON summary.
  grep -q $'\r\033\\[Kaqs-shear: ok in ' tty.txt
  tr -d '\r' < tty.txt | tail -n 1 | grep -q '^{"error"'
  tr '\r' '\n' < tty.txt | sed 's/\x1b\[K//g' | grep . | tail -n 2 | head -n 1 | grep -q '^aqs-shear: ok in .*; error: '
}
