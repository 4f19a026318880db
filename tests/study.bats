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
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/fluid/N64/phi0.30_seed1.xyz
  assert_output --regexp "fluid +1"
  refute_output --partial "eos_table"
  refute_output --partial "shear"
  # Table I needs the sheared states and fabric, not g(r), percolation or the EOS.
  run -0 /usr/bin/snakemake -n --quiet rules --configfile config/test.yaml -- results/table1.md
  assert_output --regexp "shear +4"
  assert_output --regexp "fabric +2"
  refute_output --partial "gofr"
  refute_output --partial "percolate"
  refute_output --partial "freevol"
  refute_output --partial "eos_"
}

@test "a shear density outside the initial states is refused with a clear message" {
  printf 'shear:\n  phi: ["0.99"]\n  dgamma: 1.0e-3\n  strain: 0.1\n  ftol: 1.0e-10\n  snapshot_every: 0.05\n  snapshot_from: 0\n' > bad.yaml
  run /usr/bin/snakemake -n --configfile config/test.yaml bad.yaml
  [[ $status -ne 0 ]]
  assert_output --partial "must be a subset"
}

@test "the tiny config runs end to end: EOS, sheared states, Table I and every figure" {
  run -0 /usr/bin/snakemake -c2 -q --configfile config/test.yaml
  [[ -s results/eos/eos.csv && -s results/eos/eos.png && -s results/eos/eos.pdf ]]
  for f in si_fig1 fig2 fig3a fig3d; do
    [[ -s results/figures/$f.png && -s results/figures/$f.pdf ]] || { echo "missing $f"; return 1; }
  done
  run -0 $PY -c "
import csv, h5py
rows = list(csv.DictReader(open('results/table1.csv')))
assert [r['phi'] for r in rows] == ['0.45', '0.50'], rows
assert all(int(r['configurations']) == 6 for r in rows), rows   # 2 seeds x 3 snapshots
assert all(0 <= float(r['Z']) < 12 and float(r['paper_Z']) > 0 for r in rows), rows
f = h5py.File('results/shear/N64/phi0.50_seed1.h5', 'r')
assert abs(f['particles/all/box/shear_strain/value'][-1] - 0.2) < 1e-12
assert len(f['observables/shear_stress_before/value']) == 201
print('ok')"
  assert_output "ok"
  grep -q "paper" results/table1.md
  run -0 $PY -c "
import csv; rows = list(csv.DictReader(open('results/eos/eos.csv')))
assert [r['configurations'] for r in rows] == ['2', '2', '2'], rows
for r in rows:
    p, cs = float(r['reduced_pressure']), float(r['carnahan_starling'])
    assert abs(p - cs) / cs < 0.15, (p, cs)   # 32 spheres, 2000 sweeps: a loose check
print('ok')"
  assert_output "ok"
  ls benchmarks/fluid/N64/*.tsv benchmarks/shear/N64/*.tsv >/dev/null
  # Nothing to do the second time.
  run -0 /usr/bin/snakemake -n -q --configfile config/test.yaml
  refute_output --partial "fluid"
  refute_output --partial "shear"
}
