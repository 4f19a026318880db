#!/usr/bin/env bats
# Issue 29.6: profiles/slurm/config.v8+.yaml, the profile Snakemake 8 and 9 read (for the
# snakemake-executor-plugin-slurm), checked as far as it can be without them (Snakemake here is
# Debian's 7.21; 8 is not a Debian 12 package): YAML forms, option names against Snakemake 8/9's
# and the plugin's documented ones, rules and resources against the workflow, values against the
# Snakemake 7 profile (tests/profile_v8.py has the lists and their sources). The Snakemake 7
# profile itself is run on a real SLURM by tests/slurm.bats.
bats_require_minimum_version 1.5.0
setup() {
  load helpers
  V8="$REPO/profiles/slurm/config.v8+.yaml"
  V7="$REPO/profiles/slurm/config.yaml"
}

# profile_check CHECK [V8_FILE]: tests/profile_v8.py CHECK on V8_FILE (default the profile's).
profile_check() { $PY "$REPO/tests/profile_v8.py" "$1" "${2:-$V8}" "$V7" "$REPO"; }

# variant NAME PYTHON: $BATS_TEST_TMPDIR/NAME.yaml, the profile as p (a dict) after PYTHON.
variant() {
  $PY - "$V8" "$BATS_TEST_TMPDIR/$1.yaml" "$2" <<'PY'
import sys, yaml
p = yaml.safe_load(open(sys.argv[1]))
exec(sys.argv[3])
yaml.safe_dump(p, open(sys.argv[2], "w"), sort_keys=False)
PY
}

@test "profile v8+: YAML, a mapping of options; default-resources and set-resources in Snakemake 8's mapping forms" {
  run -0 $PY -c "import yaml, sys; p = yaml.safe_load(open(sys.argv[1])); print(type(p).__name__, p['executor'])" "$V8"
  assert_output "dict slurm"
  run -0 profile_check parse
  assert_output "ok parse"
}

@test "profile v8+: every key is a Snakemake 8/9 option or a documented setting of the slurm executor plugin" {
  run -0 profile_check keys
  assert_output "ok keys"
}

@test "profile v8+: no --cluster options (removed in Snakemake 8); config.yaml keeps them for Snakemake 7" {
  run -0 profile_check removed
  assert_output "ok removed"
  run -0 grep -c '^cluster-status: *"status.py"' "$V7"   # the v7 path: status.py asked by Snakemake 7
  [[ -x $REPO/profiles/slurm/status.py ]]
}

@test "profile v8+: set-resources names rules of the workflow, and resources the workflow or the plugin uses" {
  run -0 profile_check resources
  assert_output "ok resources"
}

@test "profile v8+: the same resources and run policy as the Snakemake 7 profile" {
  run -0 profile_check same-as-v7
  assert_output "ok same-as-v7"
  # and not vacuously: the shared values are there
  run -0 $PY -c "
import yaml, sys
p = yaml.safe_load(open(sys.argv[1]))
print(p['default-resources'], p['set-resources']['freevol'], p['retries'], p['jobs'])" "$V8"
  assert_output "{'mem_mb': 1000, 'runtime': 30} {'runtime': 60, 'mem_mb': 2000} 1 200"
}

@test "profile v8+: uncommenting the partition and account lines gives a valid profile" {
  sed -E 's/^  # (slurm_(partition|account)): /  \1: /' "$V8" > "$BATS_TEST_TMPDIR/site.yaml"
  run -0 $PY -c "import yaml, sys; d = yaml.safe_load(open(sys.argv[1]))['default-resources']; print(sorted(d))" \
    "$BATS_TEST_TMPDIR/site.yaml"
  assert_output "['mem_mb', 'runtime', 'slurm_account', 'slurm_partition']"
  run -0 profile_check all "$BATS_TEST_TMPDIR/site.yaml"
}

@test "profile v8+: the checks fail on a broken profile (each mutation caught by its check)" {
  variant cluster 'p["cluster"] = "sbatch"; p["cluster-status"] = "status.py"'
  run -1 profile_check removed "$BATS_TEST_TMPDIR/cluster.yaml"
  assert_output --partial "cluster-status: Snakemake 7's cluster interface"
  variant badkey 'p["slurm-partition"] = "compute"'   # a resource, not a plugin setting
  run -1 profile_check keys "$BATS_TEST_TMPDIR/badkey.yaml"
  assert_output --partial "slurm-partition: neither"
  variant twice 'p["restart-times"] = 1'
  run -1 profile_check keys "$BATS_TEST_TMPDIR/twice.yaml"
  variant rule 'p["set-resources"]["fabrc"] = p["set-resources"].pop("fabric")'
  run -1 profile_check resources "$BATS_TEST_TMPDIR/rule.yaml"
  assert_output --partial "no rule fabrc"
  variant res 'p["set-resources"]["gofr"] = {"runtme": 30}'
  run -1 profile_check resources "$BATS_TEST_TMPDIR/res.yaml"
  assert_output --partial "gofr: runtme is a resource"
  variant drift 'p["set-resources"]["freevol"]["mem_mb"] = 3000'
  run -1 profile_check same-as-v7 "$BATS_TEST_TMPDIR/drift.yaml"
  assert_output --partial "set-resources freevol"
  variant policy 'del p["keep-going"]; p["retries"] = 3'
  run -1 profile_check same-as-v7 "$BATS_TEST_TMPDIR/policy.yaml"
  assert_output --partial "keep-going (config.yaml: True) is missing"
  assert_output --partial "retries is 3, config.yaml has restart-times 1"
  variant v7form 'p["set-resources"] = ["fabric:runtime=30"]'
  run -1 profile_check parse "$BATS_TEST_TMPDIR/v7form.yaml"
  printf 'executor: slurm\n  jobs: 200\n' > "$BATS_TEST_TMPDIR/notyaml.yaml"
  run -1 profile_check all "$BATS_TEST_TMPDIR/notyaml.yaml"
}

@test "profile v8+: Snakemake 7 still reads config.yaml beside it (a dry run through the profile)" {
  command -v /usr/bin/snakemake >/dev/null || skip "snakemake not installed"
  [[ $(/usr/bin/snakemake --version) == 7.* ]] || skip "not Snakemake 7"
  W="$BATS_TEST_TMPDIR/w"
  mkdir -p "$W"
  cp -r "$REPO/Snakefile" "$REPO/rules" "$REPO/config" "$REPO/scripts" "$REPO/report" "$REPO/profiles" "$W/"
  cd "$W"
  # config.yaml's cluster settings, not config.v8+.yaml's executor (unknown to Snakemake 7)
  run -0 /usr/bin/snakemake -n results/fluid/n~64/phi~0.30/seed~1.xyz --profile profiles/slurm --configfile config/test.yaml
  rm profiles/slurm/config.yaml
  run -1 /usr/bin/snakemake -n results/fluid/n~64/phi~0.30/seed~1.xyz --profile profiles/slurm --configfile config/test.yaml
  assert_output --partial "no config.yaml found"
}
