import glob

# The run's summary: our Table I against the paper's, the measured rule benchmarks, and the
# estimated cost of config/paper.yaml from them (scripts/estimate_cost.py, also usable alone).
# It runs last (its inputs are every figure), so the benchmarks of the whole run are read.

FIGURES = ["results/figures/%s.png" % f for f in ["si_fig1", "fig2", "fig3a", "fig3d", "si_fig6"]
           + (["fig3c"] if JAM_RATES else []) + (["fig1"] if FIG1 else []) + (["si_fig2"] if REFINE else [])
           + (["fig3b"] if FORCES else []) + (["fig3d_continued"] if PERC_CONT else []) + (["fig4"] + sorted(DEM_SERIES) if DEM else []) + (["si_fig7"] if DEM and DEM.get("modulus") else [])]

rule summary:
    input:
        table="results/table1.csv",
        figures=FIGURES,
        eos="results/eos/eos.png",
        paper_config="config/paper.yaml",
        states=["results/shear/%s.h5md" % s for s, mu in zip(GRID.instance_patterns, GRID.dataframe.mu) if mu == "0"],  # AQS runs
    output:
        md=report("results/summary.md", caption="../report/summary.rst", category="Summary"),
        bench=report("results/benchmarks.csv", caption="../report/benchmarks.rst", category="Summary"),
    log: "logs/summary.log"
    script: "../scripts/estimate_cost.py"

# The offline HTML report (scripts/make_report.py): every figure with its caption, Table I,
# the grid table, the summary and the configuration in one self-contained file. Debian's
# Snakemake 7.21 `--report` downloads its JavaScript, so it is the online alternative only.
rule report_html:
    input:
        figures=FIGURES + ["results/eos/eos.png"],
        table1="results/table1.md",
        grid="results/grid.csv",
        summary="results/summary.md",
        captions=glob.glob("report/*.rst"),
    output: "results/report.html"
    log: "logs/report_html.log"
    script: "../scripts/make_report.py"
