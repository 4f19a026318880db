# shearjam study workflow (Snakemake 7.21). The chain per (N, phi, seed): hard-sphere
# initial state (gen-hs) -> athermal quasistatic shear to steady state (aqs-shear) ->
# per-density analyses over seeds and steady snapshots (fabric, gofr, percolate) ->
# Table I and the figures; beside it the initial states' equation of state. LS jamming,
# free volumes and DEM join as those tools land (issue 7), into the same DAG.
#   snakemake -c2                                # default small config
#   snakemake -c2 results/eos/eos.png            # one target pulls only its ancestors
from snakemake.utils import validate

configfile: "config/config.yaml"
validate(config, "config/schema.yaml")

include: "rules/common.smk"
include: "rules/initial_states.smk"
include: "rules/shear.smk"
include: "rules/analysis.smk"

rule all:
    input:
        "results/eos/eos.csv",
        "results/eos/eos.png",
        "results/table1.csv",
        "results/table1.md",
        "results/figures/si_fig1.png",
        "results/figures/fig2.png",
        "results/figures/fig3a.png",
        "results/figures/fig3d.png",
