# Fig. 3c: LS jamming of the sheared steady states (Methods: the small overlaps removed by
# shrinking the diameters by the smallest factor that does it, ~1e-9 or less, then LS
# growth at rate G) at each compression rate of jamming.rates, per seed. Generic over the
# grid: results/lsjam/<state>/rate~G.h5md for any steady state.

rule ls_jam:
    input: "results/shear/%s.h5md" % STATE
    output: "results/lsjam/%s/rate~{rate}.h5md" % STATE
    log: "logs/lsjam/%s/rate~{rate}.log" % STATE
    benchmark: "benchmarks/lsjam/%s/rate~{rate}.tsv" % STATE
    resources:
        # Slow rates cost ~1/rate collision cycles: seconds at N = 256, rate 0.01.
        runtime=lambda wc: max(10, int(int(wc.n) / 2000 * 0.2 / float(wc.rate))),
        mem_mb=lambda wc: 200 + int(wc.n) // 10,
    shell:
        "sj-convert --frame -1 --format h5md {input} 2> {log}"
        " | ls-compress --shrink-overlaps --rate {wildcards.rate} --seed {wildcards.seed} - -o {output} 2>> {log}"

rule figure_3c:  # jammed density against the initial (sheared) density, one curve per rate
    input: [state_of(N, p, s, "results/lsjam", "rate~%s" % r) for r in JAM_RATES for p in SHEAR_PHIS for s in SEEDS]
    output:
        png=report("results/figures/fig3c.png", caption="../report/fig3c.rst", category="Figures"),
        pdf="results/figures/fig3c.pdf",
        csv="results/fig3c.csv",
    log: "logs/figures/fig3c.log"
    params: n=N, rates=JAM_RATES, phis=SHEAR_PHIS, seeds=SEEDS
    script: "../scripts/plot_fig3c.py"
