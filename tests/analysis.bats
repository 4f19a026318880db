#!/usr/bin/env bats
# Command-line contract and physics of the structure analyses: gofr, fabric, percolate.

bats_require_minimum_version 1.5.0
setup() {
  load helpers  # bats-support, bats-assert, PATH, summary_field, assert_one_line_error
  cd "$BATS_TEST_TMPDIR"
}

TOOLS=(gofr fabric percolate)
# The options each tool needs besides its input: fabric and percolate take no default tol.
needs() { case $1 in gofr) ;; *) echo "--tol 1e-5" ;; esac; }

@test "every analysis tool: --help to stdout with usage, options, exit status and example" {
  for tool in "${TOOLS[@]}"; do
    run -0 t "$tool" --help
    assert_output --partial "Usage: $tool"
    assert_output --partial "Exit status:"
    assert_output --partial "Examples:"
  done
}

@test "every analysis tool: --version prints one line with name and git revision" {
  for tool in "${TOOLS[@]}"; do
    run -0 t "$tool" --version
    assert_line --index 0 --regexp "^$tool [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-f]+"
    [ "${#lines[@]}" -eq 1 ]
  done
}

@test "every analysis tool: a missing input is exit 66 with one error line naming the file" {
  for tool in "${TOOLS[@]}"; do
    run -66 --separate-stderr t "$tool" $(needs "$tool") no-such-file.h5
    assert_one_line_error "$tool" "no-such-file.h5"
    [[ "$stderr" == "$tool: error: no-such-file.h5: "* ]]
    [ -z "$output" ]
  done
}

@test "every analysis tool: NaN coordinates are exit 65, and no output file is left" {
  timeout 60 gen-hs -n 20 --phi 0.2 --sweeps 0 --equil-sweeps 10 2>/dev/null | timeout 10 sj-convert -o ok.xyz 2>/dev/null
  awk 'NR == 4 { $2 = "nan" } { print }' ok.xyz > bad.xyz
  for tool in "${TOOLS[@]}"; do
    run -65 --separate-stderr t "$tool" $(needs "$tool") bad.xyz -o out.csv
    assert_one_line_error "$tool" "bad.xyz"
    [[ "$stderr" == "$tool: error: bad.xyz: "* ]]
    assert_no_output out.csv
  done
}

@test "fabric and percolate refuse to guess the contact tolerance (exit 2)" {
  timeout 60 gen-hs -n 20 --phi 0.2 --sweeps 0 --equil-sweeps 10 -o f.h5 2>/dev/null
  for tool in fabric percolate; do
    run -2 --separate-stderr t "$tool" f.h5
    [[ "$stderr" == "$tool: error: --tol is required"* ]]
  done
  run -2 --separate-stderr timeout 10 gofr --find-tol f.h5
}

@test "gofr, fabric and percolate read a gen-hs stream from stdin and end with a JSON summary" {
  for tool in "${TOOLS[@]}"; do
    run -0 --separate-stderr bash -c "timeout 60 gen-hs -n 300 --phi 0.40 --sweeps 20 --equil-sweeps 50 2>/dev/null | timeout 10 $tool $(needs "$tool") -"
    [ "$(summary_field "d['tool'], d['status']")" = "$tool ok" ]
  done
  # The default CSV output of gofr: header, then linear bins up to r_max = 3 (300 of them).
  run -0 --separate-stderr bash -c "timeout 60 gen-hs -n 300 --phi 0.40 --sweeps 20 --equil-sweeps 50 2>/dev/null | timeout 10 gofr"
  assert_line "kind,r_lo,r_hi,r,x,g,g_err,z,z_err"
  [ "$(printf '%s\n' "$output" | grep -c '^linear,')" -eq 300 ]
  [ "$(printf '%s\n' "$output" | grep -c '^log,')" -eq 0 ]  # only what was asked
}

@test "gofr --log-bins gives 70 log bins from 1e-8 to 1e-1; JSON output parses" {
  timeout 60 gen-hs -n 300 --phi 0.45 --sweeps 20 --equil-sweeps 50 -o f.h5 2>/dev/null
  run -0 --separate-stderr timeout 10 gofr --log-bins f.h5
  [ "$(printf '%s\n' "$output" | grep -c '^log,')" -eq 70 ]
  run -0 --separate-stderr timeout 10 gofr --log-bins --format json f.h5 -o g.json
  [ "$(python3 -c "import json; j=json.load(open('g.json')); print(len(j['log']['g']), len(j['linear']['g']))")" = "70 300" ]
}

@test "gofr contact value of gen-hs fluids at phi = 0.45 agrees with Carnahan-Starling 4.6582" {
  for s in 1 2 3 4 5 6; do
    timeout 120 gen-hs -n 500 --phi 0.45 --seed "$s" --sweeps 200 --equil-sweeps 300 -o "f$s.h5" 2>/dev/null
  done
  run -0 --separate-stderr timeout 30 gofr --contact-value f1.h5 f2.h5 f3.h5 f4.h5 f5.h5 f6.h5 -o g.csv
  g=$(summary_field "d['error']['g_contact']")
  e=$(summary_field "d['error']['g_contact_err']")
  echo "g(sigma+) = $g +- $e"
  # Within 3 standard errors, and the error small enough to mean something.
  python3 -c "import sys; g, e = float(sys.argv[1]), float(sys.argv[2]); sys.exit(not (abs(g - 4.6582) < 3 * e and e < 0.3))" "$g" "$e"
  # Negative control: the harness must reject the contact value at phi = 0.50 (5.9999).
  run ! python3 -c "import sys; g, e = float(sys.argv[1]), float(sys.argv[2]); sys.exit(not (abs(g - 6.0) < 3 * e and e < 0.3))" "$g" "$e"
}

@test "fabric: Table I columns with standard errors over files" {
  for s in 1 2 3; do
    timeout 60 gen-hs -n 300 --phi 0.45 --seed "$s" --sweeps 20 --equil-sweeps 50 -o "f$s.h5" 2>/dev/null
  done
  run -0 --separate-stderr timeout 10 fabric --tol 0.05 f1.h5 f2.h5 f3.h5
  for q in phi Z Z_non_rattler rattler_fraction Q6 anisotropy C1 C2 C3 "P(Z=0)"; do
    assert_line --regexp "^${q//[()]/.},[^,]+,[^,]+,3$"
  done
  run -0 --separate-stderr timeout 10 fabric --tol 0.05 --rattlers table1 --format json f1.h5 f2.h5 f3.h5 -o t.json
  python3 -c "import json; j=json.load(open('t.json')); assert len(j['per_file']) == 3 and j['rattler_rule'] == 'table1'"
}

@test "percolate: probability per N with its error; a dilute fluid does not percolate" {
  for s in 1 2; do
    timeout 60 gen-hs -n 200 --phi 0.30 --seed "$s" --sweeps 20 --equil-sweeps 50 -o "a$s.h5" 2>/dev/null
    timeout 60 gen-hs -n 300 --phi 0.30 --seed "$s" --sweeps 20 --equil-sweeps 50 -o "b$s.h5" 2>/dev/null
  done
  run -0 --separate-stderr timeout 10 percolate --tol 0.01 a1.h5 a2.h5 b1.h5 b2.h5
  assert_line --regexp "^200,2,0,0,0,"
  assert_line --regexp "^300,2,0,0,0,"
  # A generous tolerance connects everything: every configuration wraps in 3 directions.
  run -0 --separate-stderr timeout 10 percolate --tol 0.6 --wrap all a1.h5 b1.h5
  assert_line --regexp "^200,1,1,1,0,"
}
