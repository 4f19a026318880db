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

# A steady state from the committed archive (shear.restore {n, dir}: validation/n2000/states,
# one file per density, seed and strain step, made by scripts/n2000-states.sh) where the archive
# has it: no AQS, and none of its ancestors (fluid, LS jamming) are pulled. Where it has not,
# rule shear or shear_continue runs as without the key. scripts/restore_state.py checks that the
# archived state was made by this config's recipe and fails naming the option otherwise.
if RESTORE:
    ruleorder: restore_state > shear
    ruleorder: restore_state > shear_continue

    rule restore_state:
        input: restored_state
        output: "results/shear/%s.h5md" % STATE
        log: "logs/restore/%s.log" % STATE
        wildcard_constraints:
            n=str(RESTORE["n"]),
            mu="0",
            damping="0",
        params:
            recipe=lambda wc: dict(CONTINUED.get(wc.dgamma) or config["shear"], dgamma=wc.dgamma),
        resources:
            runtime=5,
            mem_mb=200,
        script: "../scripts/restore_state.py"
