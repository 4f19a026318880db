# Snakemake 7 SLURM profile: snakemake --profile profiles/slurm --configfile config/paper.yaml
cluster: "sbatch --parsable -c {threads} --mem={resources.mem_mb} -t {resources.runtime} -o logs/slurm/%j.out"
jobs: 200
default-resources: ["mem_mb=1000", "runtime=60"]
latency-wait: 60
rerun-incomplete: true
keep-going: true
