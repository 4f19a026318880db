# Structure of the steady states, per (N, phi) over all seeds and steady snapshots, then
# Table I and the figures. Each analysis asks only for the states it reads.

rule fabric:
    input: steady_states
    output: "results/analysis/N{n}/phi{phi}/fabric.json"
    log: "logs/analysis/N{n}/phi{phi}_fabric.log"
    benchmark: "benchmarks/analysis/N{n}/phi{phi}_fabric.tsv"
    shell: "{BIN}/fabric --tol {TOL} --rattlers table1 --frames all --format json {input} -o {output} 2> {log}"

rule gofr:
    input: steady_states
    output: "results/analysis/N{n}/phi{phi}/gofr.csv"
    log: "logs/analysis/N{n}/phi{phi}_gofr.log"
    benchmark: "benchmarks/analysis/N{n}/phi{phi}_gofr.tsv"
    shell: "{BIN}/gofr --log-bins --frames all {input} -o {output} 2> {log}"

rule percolate:
    input: steady_states
    output: "results/analysis/N{n}/phi{phi}/percolation.csv"
    log: "logs/analysis/N{n}/phi{phi}_percolate.log"
    benchmark: "benchmarks/analysis/N{n}/phi{phi}_percolate.tsv"
    shell: "{BIN}/percolate --tol {TOL} --frames all {input} -o {output} 2> {log}"

rule percolate_stable4:  # SI Fig. 6: Z >= D + 1 = 4 with contacts not all in one half space
    input: steady_states
    output: "results/analysis/N{n}/phi{phi}/percolation_stable4.csv"
    log: "logs/analysis/N{n}/phi{phi}_percolate-stable4.log"
    benchmark: "benchmarks/analysis/N{n}/phi{phi}_percolate-stable4.tsv"
    shell: "{BIN}/percolate --tol {TOL} --rule stable4 --frames all {input} -o {output} 2> {log}"

rule freevol:
    input: steady_states
    output: "results/analysis/N{n}/phi{phi}/freevol.csv"
    log: "logs/analysis/N{n}/phi{phi}_freevol.log"
    benchmark: "benchmarks/analysis/N{n}/phi{phi}_freevol.tsv"
    shell: "{BIN}/freevol --frames all --format csv {input} -o {output} 2> {log}"

rule table1:
    input:
        fabric=per_phi("results/analysis/N{n}/phi{phi}/fabric.json"),
        paper="config/reference/table1-paper.csv",
    output:
        csv=report("results/table1.csv", caption="../report/table1.rst", category="Table I"),
        md="results/table1.md",
    log: "logs/table1.log"
    params: n=N, phis=SHEAR_PHIS
    script: "../scripts/table1.py"

rule figure_si1:  # SI Fig. 1: Z and shear stress along the strain, per density
    input: expand("results/shear/N{n}/phi{phi}_seed{seed}.h5", n=N, phi=SHEAR_PHIS, seed=SEEDS)
    output:
        png=report("results/figures/si_fig1.png", caption="../report/si_fig1.rst", category="Figures"),
        pdf="results/figures/si_fig1.pdf",
    log: "logs/figures/si_fig1.log"
    params: n=N, phis=SHEAR_PHIS, seeds=len(SEEDS)
    script: "../scripts/plot_si_fig1.py"

rule figure_2:  # Fig. 2 (a-d): g(r) near contact, second peak, P(Z), P(v_f) in steady state
    input:
        gofr=per_phi("results/analysis/N{n}/phi{phi}/gofr.csv"),
        fabric=per_phi("results/analysis/N{n}/phi{phi}/fabric.json"),
        freevol=per_phi("results/analysis/N{n}/phi{phi}/freevol.csv"),
        jammed_gofr=expand("results/jammed/N{n}/gofr.csv", n=N),
        jammed_fabric=expand("results/jammed/N{n}/fabric.json", n=N),
        jammed_freevol=expand("results/jammed/N{n}/freevol.csv", n=N),
    output:
        png=report("results/figures/fig2.png", caption="../report/fig2.rst", category="Figures"),
        pdf="results/figures/fig2.pdf",
    log: "logs/figures/fig2.log"
    params: n=N, phis=SHEAR_PHIS, seeds=len(SEEDS)
    script: "../scripts/plot_fig2.py"

rule figure_3a:  # Fig. 3a: Z against phi, with the frictional reference relations
    input:
        fabric=per_phi("results/analysis/N{n}/phi{phi}/fabric.json"),
        paper="config/reference/table1-paper.csv",
    output:
        png=report("results/figures/fig3a.png", caption="../report/fig3a.rst", category="Figures"),
        pdf="results/figures/fig3a.pdf",
    log: "logs/figures/fig3a.log"
    params: n=N, phis=SHEAR_PHIS
    script: "../scripts/plot_fig3a.py"

rule figure_3d:  # Fig. 3d: percolation probability of Z >= 6 spheres against phi, one curve per N
    input: per_size_phi("results/analysis/N{n}/phi{phi}/percolation.csv")
    output:
        png=report("results/figures/fig3d.png", caption="../report/fig3d.rst", category="Figures"),
        pdf="results/figures/fig3d.pdf",
        csv="results/fig3d.csv",
    log: "logs/figures/fig3d.log"
    params: phis=[p for _ in PERC_SIZES for p in PERC_PHIS], rule="z6", panel="Fig. 3d"
    script: "../scripts/plot_fig3d.py"

rule figure_si6:  # SI Fig. 6: the same for the stable4 rule (Z >= 4, contacts not in one half space)
    input: per_size_phi("results/analysis/N{n}/phi{phi}/percolation_stable4.csv")
    output:
        png=report("results/figures/si_fig6.png", caption="../report/si_fig6.rst", category="Figures"),
        pdf="results/figures/si_fig6.pdf",
        csv="results/si_fig6.csv",
    log: "logs/figures/si_fig6.log"
    params: phis=[p for _ in PERC_SIZES for p in PERC_PHIS], rule="stable4", panel="SI Fig. 6"
    script: "../scripts/plot_fig3d.py"
