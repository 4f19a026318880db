#!/usr/bin/env python3
"""Checks of profiles/slurm/config.v8+.yaml (the Snakemake 8/9 profile for the SLURM executor
plugin) that need neither Snakemake 8 nor the plugin, which are not installed here
(tests/profile-v8.bats runs them):

  parse      the file is YAML, a mapping of option names, with default-resources a mapping of
             scalars and set-resources a mapping of rule: {resource: scalar} (the forms Snakemake
             8's profile parser turns into --default-resources k=v / --set-resources rule:k=v)
  keys       every top-level key is a Snakemake 8/9 long option (OPTIONS) or a documented
             setting of the plugin (PLUGIN_SETTINGS), and executor is slurm
  removed    no option of Snakemake 7's generic cluster interface (REMOVED), which Snakemake 8
             dropped; config.yaml (Snakemake 7) still has cluster and cluster-status
  resources  every set-resources rule is a rule of the workflow (rule NAME: in Snakefile and
             rules/*.smk), every resource name one the workflow's rules set or the plugin
             documents (PLUGIN_RESOURCES)
  same-as-v7 default-resources, set-resources and the run policy (every key of config.yaml but
             its --cluster ones) have the values of config.yaml, so the two cannot drift
  all        all of the above

Usage: profile_v8.py CHECK [V8_FILE [V7_FILE [REPO]]]; prints one "ok" line per check, or the
problems (one line each) and exits 1.
"""
import glob
import os
import re
import sys

import yaml

# Snakemake 8 and 9 long options (without "--") the profile may use: each is an argument of
# get_argument_parser in snakemake/cli.py of v8.0.0 and src/snakemake/cli.py of v9.0.0 and
# v9.25.2 (github.com/snakemake/snakemake), listed under "All Options" of
# https://snakemake.readthedocs.io/en/stable/executing/cli.html. retries/restart-times and
# latency-wait/output-wait are two spellings of one option; max-jobs-per-second is deprecated
# since 8.17 (for max-jobs-per-timespan, unknown to 8.0-8.16) but still read by 9.x.
OPTIONS = {
    "executor", "jobs", "cores", "local-cores", "default-resources", "set-resources",
    "set-threads", "retries", "restart-times", "latency-wait", "output-wait",
    "rerun-incomplete", "keep-going", "max-jobs-per-second", "max-status-checks-per-second",
    "seconds-between-status-checks", "printshellcmds", "show-failed-logs",
}
ALIASES = {"restart-times": "retries", "output-wait": "latency-wait"}

# Settings of snakemake-executor-plugin-slurm (its ExecutorSettings fields, prefixed "slurm-" on
# the command line and in profiles), present from plugin 0.12.0 to 2.7.1 and documented at
# https://snakemake.github.io/snakemake-plugin-catalog/plugins/executor/slurm.html
# (docs/further.md of github.com/snakemake/snakemake-executor-plugin-slurm: "Log Files").
PLUGIN_SETTINGS = {
    "slurm-logdir", "slurm-keep-successful-logs", "slurm-delete-logfiles-older-than",
    "slurm-init-seconds-before-status-checks", "slurm-requeue",
}

# Resource names the plugin documents (same page: "Standard Resources", "SLURM-specific
# Resources", GPU and MPI sections, slurm_extra).
PLUGIN_RESOURCES = {
    "runtime", "mem", "mem_mb", "mem_mb_per_cpu", "gpu", "gpu_model", "gres", "cpus_per_gpu",
    "cpus_per_task", "constraint", "clusters", "cluster", "slurm_cluster", "nodes", "tasks", "mpi",
    "slurm_account", "slurm_partition", "slurm_requeue", "slurm_extra",
}
# Resources only the executor plugin knows: not in the Snakemake 7 profile (sbatch reads
# SBATCH_PARTITION / SBATCH_ACCOUNT there), so not compared with it.
PLUGIN_ONLY = {"slurm_account", "slurm_partition"}

# Snakemake 7's generic cluster interface, removed in Snakemake 8 (docs/getting_started/
# migration.rst: --cluster* became the cluster-generic executor plugin's settings).
REMOVED = {"cluster", "cluster-status", "cluster-cancel", "cluster-config", "cluster-sync",
           "cluster-sidecar", "cluster-cancel-nargs", "drmaa", "slurm"}
V7_ONLY = {"cluster", "cluster-status", "cluster-cancel"}   # config.yaml's, replaced by executor: slurm


def load(path):
    with open(path) as f:
        return yaml.safe_load(f)


def workflow_rules(repo):
    names = set()
    for path in [os.path.join(repo, "Snakefile")] + sorted(glob.glob(os.path.join(repo, "rules", "*.smk"))):
        with open(path) as f:
            names.update(re.findall(r"^rule (\w+):", f.read(), flags=re.M))
    return names


def workflow_resources(repo):
    """Names set in the resources: blocks of rules/*.smk and the Snakefile."""
    names = set()
    for path in [os.path.join(repo, "Snakefile")] + sorted(glob.glob(os.path.join(repo, "rules", "*.smk"))):
        indent = None
        with open(path) as f:
            for line in f:
                m = re.match(r"^(\s*)resources:\s*(.*)$", line)
                if m:
                    indent = len(m.group(1))
                    names.update(re.findall(r"(\w+)\s*=", m.group(2).split("#")[0]))
                    continue
                if indent is None or not line.strip() or line.lstrip().startswith("#"):
                    continue
                if len(line) - len(line.lstrip()) <= indent:
                    indent = None
                    continue
                m = re.match(r"^\s+(\w+)\s*=", line)
                if m:
                    names.add(m.group(1))
    return names


def scalar(v):
    """A v7 "name=value" value as YAML reads it (30 -> int, 2.5 -> float, text -> str)."""
    return yaml.safe_load(v)


def v7_resources(v7):
    default = dict(s.split("=", 1) for s in v7.get("default-resources", []))
    default = {k: scalar(v) for k, v in default.items()}
    per_rule = {}
    for s in v7.get("set-resources", []):
        rule, rest = s.split(":", 1)
        name, value = rest.split("=", 1)
        per_rule.setdefault(rule, {})[name] = scalar(value)
    return default, per_rule


def check_parse(v8, v7, repo, problems):
    dr = v8.get("default-resources")
    if not isinstance(dr, dict) or not all(isinstance(v, (int, float, str)) for v in dr.values()):
        problems.append("default-resources is not a mapping resource: scalar: %r" % (dr,))
    sr = v8.get("set-resources")
    if not isinstance(sr, dict) or not all(
            isinstance(r, dict) and all(isinstance(v, (int, float, str)) for v in r.values()) for r in sr.values()):
        problems.append("set-resources is not a mapping rule: {resource: scalar}: %r" % (sr,))


def check_keys(v8, v7, repo, problems):
    for key in v8:
        if key not in OPTIONS | PLUGIN_SETTINGS:
            problems.append("%s: neither a Snakemake 8/9 option nor a setting of the slurm executor plugin" % key)
    if v8.get("executor") != "slurm":
        problems.append("executor is %r, not slurm" % (v8.get("executor"),))
    spelled = [k for k in v8 if k in ALIASES and ALIASES[k] in v8]
    for k in spelled:
        problems.append("%s and %s are the same option, given twice" % (k, ALIASES[k]))


def check_removed(v8, v7, repo, problems):
    for key in sorted(REMOVED & set(v8)):
        problems.append("%s: Snakemake 7's cluster interface, removed in Snakemake 8" % key)
    for key in ("cluster", "cluster-status"):
        if key not in v7:
            problems.append("config.yaml (Snakemake 7) has no %s: the v7 path is gone" % key)


def check_resources(v8, v7, repo, problems):
    rules = workflow_rules(repo)
    known = workflow_resources(repo) | PLUGIN_RESOURCES
    if not rules or not workflow_resources(repo):
        problems.append("found no rules or no resources in %s (parser broken?)" % repo)
    for name in v8.get("default-resources") or {}:
        if name not in known:
            problems.append("default-resources: %s is a resource neither the workflow nor the plugin uses" % name)
    for rule, res in (v8.get("set-resources") or {}).items():
        if rule not in rules:
            problems.append("set-resources: no rule %s in the workflow" % rule)
        for name in res or {}:
            if name not in known:
                problems.append("set-resources: %s: %s is a resource neither the workflow nor the plugin uses" % (rule, name))


def check_same_as_v7(v8, v7, repo, problems):
    default7, per_rule7 = v7_resources(v7)
    default8 = {k: v for k, v in (v8.get("default-resources") or {}).items() if k not in PLUGIN_ONLY}
    if default8 != default7:
        problems.append("default-resources %r differ from config.yaml's %r" % (default8, default7))
    per_rule8 = v8.get("set-resources") or {}
    for rule in sorted(set(per_rule7) | set(per_rule8)):
        a = {k: v for k, v in (per_rule8.get(rule) or {}).items() if k not in PLUGIN_ONLY}
        if a != per_rule7.get(rule, {}):
            problems.append("set-resources %s: %r here, %r in config.yaml" % (rule, a, per_rule7.get(rule, {})))
    for key, value in v7.items():
        if key in V7_ONLY or key in ("default-resources", "set-resources"):
            continue
        names = [k for k in v8 if k == key or ALIASES.get(k, k) == ALIASES.get(key, key)]
        if not names:
            problems.append("%s (config.yaml: %r) is missing" % (key, value))
        elif v8[names[0]] != value:
            problems.append("%s is %r, config.yaml has %s %r" % (names[0], v8[names[0]], key, value))


CHECKS = {"parse": check_parse, "keys": check_keys, "removed": check_removed,
          "resources": check_resources, "same-as-v7": check_same_as_v7}


def main():
    if len(sys.argv) < 2 or sys.argv[1] not in list(CHECKS) + ["all"]:
        sys.exit("usage: profile_v8.py {%s|all} [V8_FILE [V7_FILE [REPO]]]" % "|".join(CHECKS))
    repo = sys.argv[4] if len(sys.argv) > 4 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    v8_path = sys.argv[2] if len(sys.argv) > 2 else os.path.join(repo, "profiles/slurm/config.v8+.yaml")
    v7_path = sys.argv[3] if len(sys.argv) > 3 else os.path.join(repo, "profiles/slurm/config.yaml")
    try:
        v8, v7 = load(v8_path), load(v7_path)
    except (OSError, yaml.YAMLError) as e:
        print("profile-v8: %s" % e)
        sys.exit(1)
    if not isinstance(v8, dict) or not isinstance(v7, dict):
        print("profile-v8: %s or %s is not a YAML mapping of options" % (v8_path, v7_path))
        sys.exit(1)
    failed = False
    for name in list(CHECKS) if sys.argv[1] == "all" else [sys.argv[1]]:
        problems = []
        CHECKS[name](v8, v7, repo, problems)
        for p in problems:
            print("profile-v8: %s: %s" % (os.path.basename(v8_path), p))
        if problems and name == "parse":
            sys.exit(1)   # the other checks assume the forms parse checks
        failed = failed or bool(problems)
        if not problems:
            print("ok %s" % name)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
