# shearjam study workflow (Snakemake 7.21). It grows with the tools: today it builds
# the hard-sphere initial states (gen-hs) over a density x seed grid, their equation of
# state against Carnahan-Starling, and extended-XYZ exports on request. AQS, LS, analysis
# and DEM rules join as the tools land (issue 7), into the same DAG.
#   snakemake -c2                                # default small config
#   snakemake -c2 results/eos/eos.png            # one target pulls only its ancestors
from snakemake.utils import validate

configfile: "config/config.yaml"
validate(config, "config/schema.yaml")

include: "rules/common.smk"
include: "rules/initial_states.smk"

rule all:
    input:
        "results/eos/eos.csv",
        "results/eos/eos.png",
