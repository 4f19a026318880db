# Fig. 3b: distribution of contact forces P(f/<f>) in steady state at forces.phi. The steady
# states are refined with the strain step forces.dgamma (rule refine, rules/refine.smk: the
# paper's 5e-12 in config/paper.yaml, a cheaper step in the default config), then the paper's
# contact definition: diameters scaled by 1 + analysis.tol, minimised, contact forces written
# (aqs-shear --strain 0 --contacts TOL: /connectivity/contact_data/force); and the other reading
# of the paper's words, the forces of the scaled state as it is (--contact-forces rescaled:
# results/forces_rescaled), which are the geometric neighbours within tol.

# Fig. 3b's inputs: every protocol x density x seed.
FORCES_FILES = [state_of(N, p, s, FORCES_UNDER[how], "dg~%s" % FORCES_DG)
                for how in FORCES_PROTOCOLS if how != "dem" for p in FORCES_PHIS for s in SEEDS] if FORCES else []
# and the "dem" reading: Fig. 4's DEM final states at forces.dem's (mu, damping)
FORCES_FILES += dem_states([FORCES_DEM_POINT[0]], [FORCES_DEM_POINT[1]], FORCES_DEM_PHIS) if FORCES_DEM_PHIS else []

rule contacts:
    input: "results/refine/%s/dg~{dg}.h5md" % STATE
    output: "results/forces/%s/dg~{dg}.h5md" % STATE
    log: "logs/forces/%s/dg~{dg}.log" % STATE
    benchmark: "benchmarks/contacts/%s/dg~{dg}.tsv" % STATE
    params: ftol=lambda wc: AQS_STEPS[wc.dg]["ftol"], tol=TOL
    resources:
        runtime=lambda wc: max(10, int(int(wc.n) / 2000 * 10)),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell:
        "aqs-shear --strain 0 --contacts {params.tol} --ftol {params.ftol} --checkpoint-every 0"
        " {input} -o {output} 2> {log}"

rule contacts_rescaled:  # no minimisation: one force evaluation
    input: "results/refine/%s/dg~{dg}.h5md" % STATE
    output: "results/forces_rescaled/%s/dg~{dg}.h5md" % STATE
    log: "logs/forces_rescaled/%s/dg~{dg}.log" % STATE
    params: tol=TOL
    resources:
        runtime=5,
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell:
        "aqs-shear --strain 0 --contacts {params.tol} --contact-forces rescaled --checkpoint-every 0"
        " {input} -o {output} 2> {log}"

rule figure_3b:  # Fig. 3b: P(f/<f>) per density, log-log and linear panels
    input: FORCES_FILES
    output:
        png=report("results/figures/fig3b.png", caption="../report/fig3b.rst", category="Figures"),
        pdf="results/figures/fig3b.pdf",
        csv="results/fig3b.csv",
        summary="results/fig3b_summary.csv",
    log: "logs/figures/fig3b.log"
    params:
        n=N, phis=FORCES_PHIS if FORCES else [], seeds=len(SEEDS), tol=TOL,
        protocols=FORCES_PROTOCOLS if FORCES else [],
        dgamma=FORCES_DG if FORCES else "", paper_dgamma="5e-12",
        dem_point=FORCES_DEM_POINT, dem_seeds=len(DEM_SEEDS),
    script: "../scripts/plot_fig3b.py"
