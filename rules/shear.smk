# Athermal quasistatic shear of every initial state to its steady state (Methods, AQS),
# keeping snapshots of the steady part for the analyses: one job per row of the grid
# (rules/common.smk: GRID) with mu = damping = 0, at the row's strain step.

rule shear:
    input: "results/fluid/N{n}/phi{phi}_seed{seed}.h5"
    output: "results/shear/%s.h5" % STATE
    log: "logs/shear/%s.log" % STATE
    benchmark: "benchmarks/shear/%s.tsv" % STATE
    wildcard_constraints:
        mu="0",       # frictionless and quasistatic: the DEM stage takes the other rows
        damping="0",
    params:
        c=config["shear"],
    resources:
        # From the measured per-step cost (rules/common.smk: aqs_minutes).
        runtime=lambda wc: aqs_minutes(wc.n, wc.phi, config["shear"]["strain"] / float(wc.dgamma)),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell:
        "{BIN}/aqs-shear --dgamma {wildcards.dgamma} --strain {params.c[strain]} --ftol {params.c[ftol]}"
        " --snapshot-every {params.c[snapshot_every]} --snapshot-from {params.c[snapshot_from]}"
        " --checkpoint-every 600 {input} -o {output} 2> {log}"
