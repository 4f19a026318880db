# SI Fig. 2: the steady states continued with smaller strain steps (refine.steps: dgamma,
# strain, ftol; |F|_2 tolerance scaled with the step; the rule also makes the refined states
# of Fig. 3b, forces.dgamma: the same file when that step is also a refine step), then g(r) with log bins near contact
# and the cumulative neighbour number Z(r) (gofr's z column) per (phi, dgamma) over seeds.

rule refine:
    input: "results/shear/%s.h5md" % STATE
    output: "results/refine/%s/dg~{dg}.h5md" % STATE
    log: "logs/refine/%s/dg~{dg}.log" % STATE
    benchmark: "benchmarks/refine/%s/dg~{dg}.tsv" % STATE
    params: s=lambda wc: AQS_STEPS[wc.dg]
    resources:
        runtime=lambda wc: aqs_minutes(wc.n, wc.phi, AQS_STEPS[wc.dg]["strain"] / float(wc.dg)),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell:
        "sj-convert --frame -1 --format h5md {input} 2> {log}"
        " | aqs-shear --dgamma {wildcards.dg} --strain {params.s[strain]} --ftol {params.s[ftol]}"
        " --checkpoint-every 0 - -o {output} 2>> {log}"

rule refine_gofr:
    input: lambda wc: ["results/refine/%s/seed~%s/dg~%s.h5md" % (POINT.format(**dict(wc.items())), s, wc.dg) for s in point_seeds(wc)]
    output: "results/refine/%s/dg~{dg}_gofr.csv" % POINT
    log: "logs/refine/%s/dg~{dg}_gofr.log" % POINT
    params: log_min=REFINE["log_min"] if REFINE else 1e-8
    shell: "gofr --log-bins --log-min {params.log_min} --r-max 1.5 {input} -o {output} 2> {log}"

rule figure_si2:  # SI Fig. 2: g(r) near contact and Z(r) against the strain step
    input: ["results/refine/%s/dg~%s_gofr.csv" % (point_of(N, p), dg) for p in REFINE_PHIS for dg in REFINE_STEPS]
    output:
        png=report("results/figures/si_fig2.png", caption="../report/si_fig2.rst", category="Figures"),
        pdf="results/figures/si_fig2.pdf",
    log: "logs/figures/si_fig2.log"
    params: n=N, phis=REFINE_PHIS if REFINE else [], dgs=list(REFINE_STEPS) if REFINE else [], seeds=len(SEEDS), tol=TOL
    script: "../scripts/plot_si2.py"
