# Hard-sphere initial states (paper, Methods), two routes chosen by density:
# (1) phi <= initial_states.ls_above: equilibrated fluid at 0.45, MC compression or expansion
#     to phi, production sweeps measuring the pressure;
# (2) phi > ls_above: LS jamming (ls-compress) of the fluid at 0.45, then the box of the
#     jammed packing rescaled to phi (gen-hs --from).
# Both write results/fluid/..., so the shear and analysis rules do not care which route ran.

rule jammed:  # LS jamming of the 0.45 fluid (Methods: packings at phi_j)
    input: "results/fluid/n~{n}/phi~%s/seed~{seed}.h5md" % LS_FROM
    output: "results/jammed/n~{n}/seed~{seed}.h5md"
    log: "logs/jammed/n~{n}/seed~{seed}.log"
    benchmark: "benchmarks/jammed/n~{n}/seed~{seed}.tsv"
    params: rate=config["initial_states"]["ls_rate"]  # default: config/schema.yaml
    resources:
        runtime=lambda wc: max(10, int(int(wc.n) / 2000 * 10)),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell: "ls-compress --rate {params.rate} --unit-diameter --seed {wildcards.seed} {input} -o {output} 2> {log}"

rule fluid:
    input: initial_route_input
    output: "results/fluid/n~{n}/phi~{phi}/seed~{seed}.h5md"
    log: "logs/fluid/n~{n}/phi~{phi}/seed~{seed}.log"
    benchmark: "benchmarks/fluid/n~{n}/phi~{phi}/seed~{seed}.tsv"
    params: cmd=initial_route_command
    resources:
        # MC: ~(equil + sweeps) N moves; a few minutes at N = 2000 (benchmarks/fluid).
        runtime=lambda wc: max(10, int(int(wc.n) / 2000 * 30)),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell: "{params.cmd} -o {output} 2> {log}"

rule export_xyz:
    input: "results/fluid/n~{n}/phi~{phi}/seed~{seed}.h5md"
    output: "results/fluid/n~{n}/phi~{phi}/seed~{seed}.xyz"
    log: "logs/export/n~{n}/phi~{phi}/seed~{seed}.log"
    shell: "sj-convert {input} -o {output} 2> {log}"

rule eos_table:  # the MC-route states only: the LS route has no production sweeps
    input: expand("results/fluid/n~{n}/phi~{phi}/seed~{seed}.h5md", n=N, phi=MC_PHIS, seed=SEEDS)
    output: "results/eos/eos.csv"
    log: "logs/eos/eos_table.log"
    script: "../scripts/eos_table.py"

rule eos_figure:
    input: "results/eos/eos.csv"
    output:
        png=report("results/eos/eos.png", caption="../report/eos.rst", category="Initial states"),
        pdf="results/eos/eos.pdf",
    log: "logs/eos/eos_figure.log"
    script: "../scripts/plot_eos.py"
