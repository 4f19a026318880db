#!/usr/bin/env bats
# The Snakemake study: configs validate, dry runs build the DAG, a target pulls only its
# ancestors, and the tiny config runs end to end with well-formed outputs.
bats_require_minimum_version 1.5.0
setup() {
  load helpers
  command -v /usr/bin/snakemake >/dev/null || skip "snakemake not installed"
  W="$BATS_TEST_TMPDIR/w"
  mkdir -p "$W"
  cp -r "$REPO/Snakefile" "$REPO/rules" "$REPO/config" "$REPO/scripts" "$W/"
  ln -s "$REPO/bin" "$W/bin"
  cd "$W"
}

@test "dry runs of the default and the paper config build the DAG" {
  run -0 /usr/bin/snakemake -n -q
  assert_output --partial "fluid"
  run -0 /usr/bin/snakemake -n -q --configfile config/paper.yaml
  assert_output --regexp "fluid +350"
}

@test "the schema rejects a bad config with a clear message" {
  printf 'initial_states:\n  n: -5\n  phi: ["0.3"]\n  seeds: 1\n  equil_sweeps: 1\n  sweeps: 1\n' > bad.yaml
  run /usr/bin/snakemake -n --configfile bad.yaml
  [[ $status -ne 0 ]]
  assert_output --partial "minimum"
}

@test "a single target pulls only its own ancestors" {
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/fluid/N32/phi0.30_seed1.xyz
  assert_output --regexp "fluid +1"
  refute_output --partial "eos_table"
}

@test "the tiny config runs end to end: EOS table and figure" {
  run -0 /usr/bin/snakemake -c2 -q --configfile config/test.yaml
  [[ -s results/eos/eos.csv && -s results/eos/eos.png && -s results/eos/eos.pdf ]]
  run -0 $PY -c "
import csv; rows = list(csv.DictReader(open('results/eos/eos.csv')))
assert [r['configurations'] for r in rows] == ['2', '2'], rows
for r in rows:
    p, cs = float(r['reduced_pressure']), float(r['carnahan_starling'])
    assert abs(p - cs) / cs < 0.15, (p, cs)   # 32 spheres, 2000 sweeps: a loose check
print('ok')"
  assert_output "ok"
  ls benchmarks/fluid/N32/*.tsv >/dev/null
  # Nothing to do the second time.
  run -0 /usr/bin/snakemake -n -q --configfile config/test.yaml
  refute_output --partial "fluid"
}
