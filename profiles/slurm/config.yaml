# Snakemake 7 SLURM profile: snakemake --profile profiles/slurm --configfile config/paper.yaml
# One core per job (every tool is single-threaded). Runtimes (minutes) and memory (MB):
# the heavy rules (fluid, jammed, shear, strain_series, refine, ls_jam) compute theirs from
# the job's N, strain and d_gamma in rules/*.smk, scaled from the measured benchmarks
# (benchmarks/, bench/RESULTS.md: ~5-8 ms per AQS step at N = 2000, phi = 0.58); the per-density
# analyses over 50 seeds x 16 steady snapshots at N = 2000 are set here (scaled from the
# default study's benchmarks by N x configurations, with a safety factor of ~3).
# Partition and account: sbatch reads them from the environment, so set them before launching:
#   export SBATCH_PARTITION=compute SBATCH_ACCOUNT=myproject   (placeholders: your site's names)
# or add "-p PARTITION -A ACCOUNT" to the sbatch line below.
cluster: "mkdir -p logs/slurm && sbatch --parsable -J sj-{rule} -c {threads} --mem={resources.mem_mb} -t {resources.runtime} -o logs/slurm/%j.out"
# A job that SLURM ends (time limit, memory, node failure, scancel) is reported failed by
# status.py and resubmitted once (restart-times); Ctrl-C in Snakemake scancels its jobs.
cluster-status: "status.py"
cluster-cancel: "scancel"
restart-times: 1
jobs: 200
default-resources: ["mem_mb=1000", "runtime=30"]
set-resources:
  - "fabric:runtime=30"
  - "gofr:runtime=30"
  - "percolate:runtime=30"
  - "freevol:runtime=60"
  - "freevol:mem_mb=2000"
  - "strain_freevol:runtime=30"
  - "table1:runtime=5"
latency-wait: 60
rerun-incomplete: true
keep-going: true
max-jobs-per-second: 10
