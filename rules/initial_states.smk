# Hard-sphere initial states (paper, Methods): equilibrated fluid at 0.45, MC compression
# or expansion to each density, production sweeps measuring the pressure.

rule fluid:
    output: "results/fluid/N{n}/phi{phi}_seed{seed}.h5"
    log: "logs/fluid/N{n}/phi{phi}_seed{seed}.log"
    benchmark: "benchmarks/fluid/N{n}/phi{phi}_seed{seed}.tsv"
    params:
        equil=config["initial_states"]["equil_sweeps"],
        sweeps=config["initial_states"]["sweeps"],
    shell:
        "{BIN}/gen-hs -n {wildcards.n} --phi {wildcards.phi} --seed {wildcards.seed}"
        " --equil-sweeps {params.equil} --sweeps {params.sweeps} -o {output} 2> {log}"

rule export_xyz:
    input: "results/fluid/N{n}/phi{phi}_seed{seed}.h5"
    output: "results/fluid/N{n}/phi{phi}_seed{seed}.xyz"
    log: "logs/export/N{n}/phi{phi}_seed{seed}.log"
    shell: "{BIN}/sj-convert {input} -o {output} 2> {log}"

rule eos_table:
    input: expand("results/fluid/N{n}/phi{phi}_seed{seed}.h5", n=N, phi=PHIS, seed=SEEDS)
    output: "results/eos/eos.csv"
    log: "logs/eos/eos_table.log"
    script: "../scripts/eos_table.py"

rule eos_figure:
    input: "results/eos/eos.csv"
    output: png="results/eos/eos.png", pdf="results/eos/eos.pdf"
    log: "logs/eos/eos_figure.log"
    script: "../scripts/plot_eos.py"
