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
        # Measured (bench/RESULTS.md): ~8 ms per step at N = 2000, phi = 0.58 on one core.
        runtime=lambda wc: max(10, int(2 * config["shear"]["strain"] / config["shear"]["dgamma"] * 8e-3 * int(wc.n) / 2000 / 60)),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell:
        "{BIN}/aqs-shear --dgamma {params.c[dgamma]} --strain {params.c[strain]} --ftol {params.c[ftol]}"
        " --snapshot-every {params.c[snapshot_every]} --snapshot-from {params.c[snapshot_from]}"
        " --checkpoint-every 600 {input} -o {output} 2> {log}"
