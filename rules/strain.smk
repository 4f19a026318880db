# Fig. 1: the structure along the strain at one density (figure1.phi): one AQS run per seed
# from the initial state with a snapshot every figure1.snapshot_every, each requested strain
# cut out as its own single-frame file (sj-convert --frame; strain 0 is the initial state),
# then the usual analyses per strain over seeds.

rule strain_series:
    input: "results/fluid/n~{n}/phi~{phi}/seed~{seed}.h5md"
    output: "results/strain/n~{n}/phi~{phi}/seed~{seed}/series.h5md"
    log: "logs/strain/n~{n}/phi~{phi}/seed~{seed}/series.log"
    benchmark: "benchmarks/strain/n~{n}/phi~{phi}/seed~{seed}/series.tsv"
    params:
        c=config["shear"],
        every=FIG1["snapshot_every"] if FIG1 else 0,
        strain=max(float(g) for g in FIG1_STRAINS) if FIG1 else 0,
    resources:
        runtime=lambda wc: aqs_minutes(wc.n, wc.phi, max(float(g) for g in FIG1_STRAINS) / config["shear"]["dgamma"]),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell:
        "aqs-shear --dgamma {params.c[dgamma]} --strain {params.strain} --ftol {params.c[ftol]}"
        " --snapshot-every {params.every} --snapshot-from 0 --checkpoint-every 600 {input} -o {output} 2> {log}"

rule strain_frame:
    input: strain_frame_input
    output: "results/strain/n~{n}/phi~{phi}/seed~{seed}/gamma~{gamma}.h5md"
    log: "logs/strain/n~{n}/phi~{phi}/seed~{seed}/gamma~{gamma}.log"
    params: frame=lambda wc: 0 if float(wc.gamma) == 0 else strain_frame_index(wc.gamma)
    shell: "sj-convert --frame {params.frame} --format h5md {input} -o {output} 2> {log}"

rule strain_fabric:
    input: strain_frames
    output: "results/strain/n~{n}/phi~{phi}/gamma~{gamma}/fabric.json"
    log: "logs/strain/n~{n}/phi~{phi}/gamma~{gamma}/fabric.log"
    params: tol=TOL
    shell: "fabric --tol {params.tol} --rattlers table1 --frames all --format json {input} -o {output} 2> {log}"

rule strain_gofr:
    input: strain_frames
    output: "results/strain/n~{n}/phi~{phi}/gamma~{gamma}/gofr.csv"
    log: "logs/strain/n~{n}/phi~{phi}/gamma~{gamma}/gofr.log"
    shell: "gofr --log-bins --frames all {input} -o {output} 2> {log}"

rule strain_freevol:
    input: strain_frames
    output: "results/strain/n~{n}/phi~{phi}/gamma~{gamma}/freevol.csv"
    log: "logs/strain/n~{n}/phi~{phi}/gamma~{gamma}/freevol.log"
    benchmark: "benchmarks/strain/n~{n}/phi~{phi}/gamma~{gamma}/freevol.tsv"
    params: max_error=FREEVOL_MAX_ERROR
    shell: "freevol --frames all --max-error {params.max_error} --format csv {input} -o {output} 2> {log}"

rule figure_1:  # Fig. 1 (a-d): g(r) near contact, second peak, P(Z), P(v_f) along the strain
    input:
        gofr=fig1_inputs("gofr.csv"),
        fabric=fig1_inputs("fabric.json"),
        freevol=fig1_inputs("freevol.csv"),
        jammed_gofr=expand("results/jammed/n~{n}/gofr.csv", n=N),
        jammed_fabric=expand("results/jammed/n~{n}/fabric.json", n=N),
        jammed_freevol=expand("results/jammed/n~{n}/freevol.csv", n=N),
    output:
        png=report("results/figures/fig1.png", caption="../report/fig1.rst", category="Figures"),
        pdf="results/figures/fig1.pdf",
    log: "logs/figures/fig1.log"
    params: n=N, phi=FIG1_PHI if FIG1 else "", strains=FIG1_STRAINS if FIG1 else [], seeds=len(SEEDS)
    script: "../scripts/plot_fig1.py"

# The nearly jammed reference of Figs. 1 and 2 (the paper's thick green lines at 0.639): the
# LS-jammed packings of rule jammed, analysed like the steady states.
rule jammed_fabric:
    input: expand("results/jammed/n~{{n}}/seed~{seed}.h5md", seed=SEEDS)
    output: "results/jammed/n~{n}/fabric.json"
    log: "logs/jammed/n~{n}/fabric.log"
    params: tol=TOL
    shell: "fabric --tol {params.tol} --rattlers table1 --format json {input} -o {output} 2> {log}"

rule jammed_gofr:
    input: expand("results/jammed/n~{{n}}/seed~{seed}.h5md", seed=SEEDS)
    output: "results/jammed/n~{n}/gofr.csv"
    log: "logs/jammed/n~{n}/gofr.log"
    shell: "gofr --log-bins {input} -o {output} 2> {log}"

rule jammed_freevol:
    input: expand("results/jammed/n~{{n}}/seed~{seed}.h5md", seed=SEEDS)
    output: "results/jammed/n~{n}/freevol.csv"
    log: "logs/jammed/n~{n}/freevol.log"
    params: max_error=FREEVOL_MAX_ERROR
    shell: "freevol --max-error {params.max_error} --format csv {input} -o {output} 2> {log}"
