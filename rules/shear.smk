# Athermal quasistatic shear of every initial state to its steady state (Methods, AQS),
# keeping snapshots of the steady part for the analyses.

rule shear:
    input: "results/fluid/N{n}/phi{phi}_seed{seed}.h5"
    output: "results/shear/N{n}/phi{phi}_seed{seed}.h5"
    log: "logs/shear/N{n}/phi{phi}_seed{seed}.log"
    benchmark: "benchmarks/shear/N{n}/phi{phi}_seed{seed}.tsv"
    params:
        c=config["shear"],
    resources:
        # From the measured per-step cost (rules/common.smk: aqs_minutes).
        runtime=lambda wc: aqs_minutes(wc.n, wc.phi, config["shear"]["strain"] / config["shear"]["dgamma"]),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell:
        "{BIN}/aqs-shear --dgamma {params.c[dgamma]} --strain {params.c[strain]} --ftol {params.c[ftol]}"
        " --snapshot-every {params.c[snapshot_every]} --snapshot-from {params.c[snapshot_from]}"
        " --checkpoint-every 600 {input} -o {output} 2> {log}"
