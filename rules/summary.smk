# The run's summary: our Table I against the paper's, the measured rule benchmarks, and the
# estimated cost of config/paper.yaml from them (scripts/estimate_cost.py, also usable alone).
# It runs last (its inputs are every figure), so the benchmarks of the whole run are read.

FIGURES = ["results/figures/%s.png" % f for f in ["si_fig1", "fig2", "fig3a", "fig3d", "si_fig6"]
           + (["fig3c"] if JAM_RATES else []) + (["fig1"] if FIG1 else []) + (["si_fig2"] if REFINE else [])
           + (["fig3b"] if FORCES else [])]

rule summary:
    input:
        table="results/table1.csv",
        figures=FIGURES,
        eos="results/eos/eos.png",
        paper_config="config/paper.yaml",
    output:
        md=report("results/summary.md", caption="../report/summary.rst", category="Summary"),
        bench=report("results/benchmarks.csv", caption="../report/benchmarks.rst", category="Summary"),
    log: "logs/summary.log"
    script: "../scripts/estimate_cost.py"
