# Structure of the steady states, per grid point (rules/common.smk: POINT) over all seeds and
# steady snapshots (a DEM point: the final states), then Table I, the figures and the grid
# table. Each analysis asks only for the states it reads.

rule fabric:
    input: steady_states
    output: "results/analysis/%s/fabric.json" % POINT
    log: "logs/analysis/%s/fabric.log" % POINT
    benchmark: "benchmarks/analysis/%s/fabric.tsv" % POINT
    params: frames=point_frames, tol=TOL
    shell: "fabric --tol {params.tol} --rattlers table1 --frames {params.frames} --format json {input} -o {output} 2> {log}"

rule gofr:
    input: steady_states
    output: "results/analysis/%s/gofr.csv" % POINT
    log: "logs/analysis/%s/gofr.log" % POINT
    benchmark: "benchmarks/analysis/%s/gofr.tsv" % POINT
    params: frames=point_frames
    shell: "gofr --log-bins --frames {params.frames} {input} -o {output} 2> {log}"

rule percolate:
    input: steady_states
    output: "results/analysis/%s/percolation.csv" % POINT
    log: "logs/analysis/%s/percolate.log" % POINT
    benchmark: "benchmarks/analysis/%s/percolate.tsv" % POINT
    params: frames=point_frames, tol=TOL
    shell: "percolate --tol {params.tol} --frames {params.frames} {input} -o {output} 2> {log}"

rule percolate_stable4:  # SI Fig. 6: Z >= D + 1 = 4 with contacts not all in one half space
    input: steady_states
    output: "results/analysis/%s/percolation_stable4.csv" % POINT
    log: "logs/analysis/%s/percolate-stable4.log" % POINT
    benchmark: "benchmarks/analysis/%s/percolate-stable4.tsv" % POINT
    params: frames=point_frames, tol=TOL
    shell: "percolate --tol {params.tol} --rule stable4 --frames {params.frames} {input} -o {output} 2> {log}"

rule freevol:
    input: steady_states
    output: "results/analysis/%s/freevol.csv" % POINT
    log: "logs/analysis/%s/freevol.log" % POINT
    benchmark: "benchmarks/analysis/%s/freevol.tsv" % POINT
    params: frames=point_frames, max_error=FREEVOL_MAX_ERROR
    shell: "freevol --frames {params.frames} --max-error {params.max_error} --format csv {input} -o {output} 2> {log}"

rule table1:
    input:
        fabric=per_phi("fabric.json"),
        paper="config/reference/table1-paper.csv",
    output:
        csv=report("results/table1.csv", caption="../report/table1.rst", category="Table I"),
        md="results/table1.md",
    log: "logs/table1.log"
    params: n=N, phis=SHEAR_PHIS
    script: "../scripts/table1.py"

rule figure_si1:  # SI Fig. 1: Z and shear stress along the strain, per density
    input: [state_of(N, p, s) for p in SHEAR_PHIS for s in SEEDS]
    output:
        png=report("results/figures/si_fig1.png", caption="../report/si_fig1.rst", category="Figures"),
        pdf="results/figures/si_fig1.pdf",
    log: "logs/figures/si_fig1.log"
    params: n=N, phis=SHEAR_PHIS, seeds=len(SEEDS)
    script: "../scripts/plot_si_fig1.py"

rule figure_2:  # Fig. 2 (a-d): g(r) near contact, second peak, P(Z), P(v_f) in steady state
    input:
        gofr=per_phi("gofr.csv"),
        fabric=per_phi("fabric.json"),
        freevol=per_phi("freevol.csv"),
        jammed_gofr=expand("results/jammed/n~{n}/gofr.csv", n=N),
        jammed_fabric=expand("results/jammed/n~{n}/fabric.json", n=N),
        jammed_freevol=expand("results/jammed/n~{n}/freevol.csv", n=N),
    output:
        png=report("results/figures/fig2.png", caption="../report/fig2.rst", category="Figures"),
        pdf="results/figures/fig2.pdf",
    log: "logs/figures/fig2.log"
    params: n=N, phis=SHEAR_PHIS, seeds=len(SEEDS)
    script: "../scripts/plot_fig2.py"

rule figure_3a:  # Fig. 3a: Z against phi, with the frictional reference relations
    input:
        fabric=per_phi("fabric.json"),
        paper="config/reference/table1-paper.csv",
        iso=iso_states("fabric"),   # frictional packings by Silbert's protocol (Fig. 4 (d)'s ISO)
    output:
        png=report("results/figures/fig3a.png", caption="../report/fig3a.rst", category="Figures"),
        pdf="results/figures/fig3a.pdf",
    log: "logs/figures/fig3a.log"
    params: n=N, phis=SHEAR_PHIS
    script: "../scripts/plot_fig3a.py"

rule figure_3d:  # Fig. 3d: percolation probability of Z >= 6 spheres against phi, one curve per N
    input: per_size_phi("percolation.csv")
    output:
        png=report("results/figures/fig3d.png", caption="../report/fig3d.rst", category="Figures"),
        pdf="results/figures/fig3d.pdf",
        csv="results/fig3d.csv",
    log: "logs/figures/fig3d.log"
    params: phis=[p for _ in PERC_SIZES for p in PERC_PHIS], rule="z6", panel="Fig. 3d"
    script: "../scripts/plot_fig3d.py"

rule figure_3d_continued:  # Fig. 3d again, from the states continued at percolation.continued.dgamma
    input: per_size_phi("percolation.csv", PERC_CONT_DG) if PERC_CONT else []
    output:
        png=report("results/figures/fig3d_continued.png", caption="../report/fig3d_continued.rst", category="Figures"),
        pdf="results/figures/fig3d_continued.pdf",
        csv="results/fig3d_continued.csv",
    log: "logs/figures/fig3d_continued.log"
    params: phis=[p for _ in PERC_SIZES for p in PERC_CONT_PHIS], rule="z6",
            panel="Fig. 3d at d_gamma = %s (continued)" % PERC_CONT_DG
    script: "../scripts/plot_fig3d.py"

rule figure_si6:  # SI Fig. 6: the same for the stable4 rule (Z >= 4, contacts not in one half space)
    input: per_size_phi("percolation_stable4.csv")
    output:
        png=report("results/figures/si_fig6.png", caption="../report/si_fig6.rst", category="Figures"),
        pdf="results/figures/si_fig6.pdf",
        csv="results/si_fig6.csv",
    log: "logs/figures/si_fig6.log"
    params: phis=[p for _ in PERC_SIZES for p in PERC_PHIS], rule="stable4", panel="SI Fig. 6"
    script: "../scripts/plot_fig3d.py"

rule grid_table:  # every grid point (Table I's, Fig. 3d's, config `points`): structure per point
    input: ["results/analysis/%s/fabric.json" % p for p in POINTS.instance_patterns]
    output: report("results/grid.csv", caption="../report/grid.rst", category="Table I")
    log: "logs/grid_table.log"
    params: points=POINTS.dataframe.to_dict("records")
    script: "../scripts/grid_table.py"
