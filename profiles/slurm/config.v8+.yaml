# Snakemake 8 and 9 SLURM profile, for the executor plugin (pip install snakemake-executor-plugin-slurm,
# version >= 0.12 for the slurm-logdir / slurm-keep-successful-logs settings):
#   snakemake --profile profiles/slurm --configfile config/paper.yaml
# Snakemake >= 8 reads this file instead of config.yaml in the same directory (the highest
# config.vN+.yaml with N <= its major version wins; config.yaml is the version-agnostic fallback):
# https://snakemake.readthedocs.io/en/v8.0.0/executing/cli.html#profiles and
# https://snakemake.readthedocs.io/en/stable/getting_started/migration.html (Profiles).
# Snakemake 7 reads only config.yaml (the --cluster profile, with status.py); keep the two in step:
# tests/profile-v8.bats compares the resources and the run policy of both files.
#
# Option names are Snakemake's long options without "--" (snakemake --help; src/snakemake/cli.py of
# v8.0.0 and v9.x; https://snakemake.readthedocs.io/en/stable/executing/cli.html#all-options), and
# the plugin's settings, prefixed "slurm-", and resource names (slurm_partition, slurm_account,
# runtime, mem_mb) are from the plugin's documentation:
# https://snakemake.github.io/snakemake-plugin-catalog/plugins/executor/slurm.html
# (docs/further.md of github.com/snakemake/snakemake-executor-plugin-slurm).
#
# Job status (sacct/squeue) and scancel on Ctrl-C are built into the plugin: no status.py, no
# cluster-status or cluster-cancel (the generic --cluster interface is gone in Snakemake 8).
# One core per job (every tool is single-threaded; the plugin passes threads as --cpus-per-task).
executor: slurm

# A job that SLURM ends (time limit, memory, node failure, scancel) is reported failed by the
# plugin and resubmitted once (--retries; "restart-times" in Snakemake 7, still an alias).
retries: 1
jobs: 200
latency-wait: 60
rerun-incomplete: true
keep-going: true
# Deprecated since Snakemake 8.17 in favour of max-jobs-per-timespan ("10/1s"), which 8.0-8.16
# do not know; 9.x still accepts this one and converts it.
max-jobs-per-second: 10

# Runtimes in minutes (--time), memory in MB (--mem). The heavy rules (fluid, jammed, shear,
# strain_series, refine, ls_jam, ...) compute theirs from the job's N, strain and d_gamma in
# rules/*.smk; the per-density analyses at N = 2000 are set here (see config.yaml for how).
default-resources:
  mem_mb: 1000
  runtime: 30
  # Partition and account: uncomment and put your site's names (placeholders below). Left
  # unset, the plugin uses the cluster's default partition and guesses the account (sacctmgr),
  # which fails on sites that require one. On the command line, --default-resources replaces
  # this whole mapping, so give mem_mb=1000 runtime=30 there too.
  # slurm_partition: "compute"
  # slurm_account: "myproject"

set-resources:
  fabric:
    runtime: 30
  gofr:
    runtime: 30
  percolate:
    runtime: 30
  freevol:
    runtime: 60
    mem_mb: 2000
  strain_freevol:
    runtime: 30
  table1:
    runtime: 5

# SLURM's job logs: logs/slurm/RULE/WILDCARDS/JOBID.log (the plugin's default is
# .snakemake/slurm_logs), all kept, as with the Snakemake 7 profile (the plugin otherwise deletes
# the logs of successful jobs, and those of failed ones after 10 days).
slurm-logdir: "logs/slurm"
slurm-keep-successful-logs: true
