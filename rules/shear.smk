# Athermal quasistatic shear of every initial state to its steady state (Methods, AQS),
# keeping snapshots of the steady part for the analyses: one job per row of the grid
# (rules/common.smk: GRID) with mu = damping = 0, at the row's strain step.

# Strain steps sheared from the initial state (every grid step but the continued ones).
FRESH_DGAMMAS = "|".join(sorted(set(GRID.dataframe.dgamma) - set(CONTINUED))).replace(".", r"\.") or "none"

rule shear:
    input: "results/fluid/n~{n}/phi~{phi}/seed~{seed}.h5md"
    output: "results/shear/%s.h5md" % STATE
    log: "logs/shear/%s.log" % STATE
    benchmark: "benchmarks/shear/%s.tsv" % STATE
    wildcard_constraints:
        mu="0",       # frictionless and quasistatic: the DEM stage takes the other rows
        damping="0",
        dgamma=FRESH_DGAMMAS,  # the continued steps are rule shear_continue's
    params:
        c=config["shear"],
    resources:
        # From the measured per-step cost (rules/common.smk: aqs_minutes).
        runtime=lambda wc: aqs_minutes(wc.n, wc.phi, config["shear"]["strain"] / float(wc.dgamma)),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell:
        "aqs-shear --dgamma {wildcards.dgamma} --strain {params.c[strain]} --ftol {params.c[ftol]}"
        " --snapshot-every {params.c[snapshot_every]} --snapshot-from {params.c[snapshot_from]}"
        " --checkpoint-every 600 {input} -o {output} 2> {log}"

# A steady state continued with a smaller strain step (shear.continued: dgamma, strain, ftol,
# snapshot_every, snapshot_from): the final frame of the state at shear.dgamma, sheared on for
# `strain` at the row's dgamma, its snapshots from `snapshot_from` of this run are the row's.
rule shear_continue:
    input: lambda wc: state_of(wc.n, wc.phi, wc.seed)
    output: "results/shear/%s.h5md" % STATE
    log: "logs/shear/%s.log" % STATE
    benchmark: "benchmarks/shear/%s.tsv" % STATE
    wildcard_constraints:
        mu="0",
        damping="0",
        dgamma="|".join(sorted(CONTINUED)).replace(".", r"\.") or "none",
    params:
        c=lambda wc: CONTINUED[wc.dgamma],
    resources:
        runtime=lambda wc: aqs_minutes(wc.n, wc.phi, CONTINUED[wc.dgamma]["strain"] / float(wc.dgamma)),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell:
        "sj-convert --frame -1 --format h5md {input} 2> {log}"
        " | aqs-shear --dgamma {wildcards.dgamma} --strain {params.c[strain]} --ftol {params.c[ftol]}"
        " --snapshot-every {params.c[snapshot_every]} --snapshot-from {params.c[snapshot_from]}"
        " --checkpoint-every 0 - -o {output} 2>> {log}"
