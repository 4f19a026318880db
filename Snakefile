# shearjam study workflow (Snakemake 7.21). The chain per (N, phi, seed): hard-sphere
# initial state (gen-hs MC, or LS jamming + decompression above initial_states.ls_above) ->
# athermal quasistatic shear to steady state (aqs-shear) -> per-density analyses over seeds
# and steady snapshots (fabric, gofr, percolate, freevol) -> Table I and the figures; beside
# it: the strain series of Fig. 1, LS jamming of the sheared states (Fig. 3c), refinement
# with smaller strain steps (SI Fig. 2), percolation at several N (Fig. 3d, SI Fig. 6), contact
# forces of refined steady states (Fig. 3b), frictional DEM of the steady states (Fig. 4, SI
# Figs. 3-5: grid rows with mu > 0), the initial states' equation of state, and a summary with
# the cost of the paper-size study.
#   snakemake -c2                                # default small config
#   snakemake -c2 results/eos/eos.png            # one target pulls only its ancestors
#   results/report.html                          # offline HTML report (rule report_html)
#   snakemake --report results/snakemake-report.html   # Snakemake's own (needs network)
import os

from snakemake.utils import min_version, validate

min_version("7.21")  # Debian 12's; profiles/slurm/config.v8+.yaml for Snakemake 8 and 9

# The rules' scripts import their helpers (scripts/sjio.py) from here: Snakemake runs a copy of
# each script from .snakemake/scripts, whose own directory has no sjio. (Set, not required:
# envvars, which the lint suggests for os.environ[...], asserts a variable the user must give.)
_pythonpath = [os.path.abspath("scripts"), os.environ.get("PYTHONPATH", "")]
os.environ.update(PYTHONPATH=os.pathsep.join(p for p in _pythonpath if p))

# The tools of this checkout (make builds them into bin/) come first on every job's PATH, also
# on a cluster node (jobs start in the working directory); Snakemake's own strict-mode prefix kept.
shell.prefix('set -euo pipefail; export PATH="$PWD/bin:$PATH"; ')

# `snakemake --lint` finds one kind of lint only, "Specify a conda environment or container for
# each rule", and it is left on purpose: the rules run this checkout's own binaries (make) and
# Debian's python3 packages (scripts/install-deps.sh); conda channels and container registries
# are outside the project's dependency policy (Debian packages only). tests/study.bats checks
# that no other lint appears.
configfile: "config/config.yaml"
# The config checked before any job (rules/config.smk): a user's --configfile replaces the
# default, unknown sections are named, the schema validates, densities are in range.
include: "rules/config.smk"

report: "report/workflow.rst"

# Light rules (figures, tables, summaries: seconds each) run where Snakemake runs, not through
# the cluster queue (profiles/slurm).
localrules: all, table1, grid_table, eos_table, eos_figure, export_xyz, summary, report_html, figure_1, figure_2, figure_3a, figure_3b, figure_3c, figure_3d, figure_si1, figure_si2, figure_si6, figure_si7, figure_4, figure_dem_series

include: "rules/common.smk"
include: "rules/initial_states.smk"
include: "rules/shear.smk"
include: "rules/analysis.smk"
include: "rules/strain.smk"
include: "rules/jamming.smk"
include: "rules/refine.smk"
include: "rules/forces.smk"
include: "rules/dem.smk"
include: "rules/balance.smk"
include: "rules/summary.smk"

rule all:
    input:
        "results/eos/eos.csv",
        "results/eos/eos.png",
        "results/table1.csv",
        "results/table1.md",
        "results/grid.csv",
        FIGURES,
        "results/summary.md",
        "results/report.html",

# A failed run says what it is missing: each failed job's rule, the output it did not make and
# its tool's one-line error, on stderr and in results/failures.md (scripts/failure_report.py).
onerror:
    shell("python3 scripts/failure_report.py {log} results/failures.md || true")  # stdlib only: any python3
