#!/usr/bin/env bash
# The reference study (config/reference.yaml) in stages, so that results arrive in the order
# they are needed: (A) phi = 0.58 at both d_gamma, (B) the other MC densities, (C) the Fig. 3d
# sizes around the Z >= 6 crossing, then everything. Each stage is scripts/run-reference.sh
# with its targets (Snakemake resumes; a finished stage costs a dry run).
#   CORES=2 scripts/run-reference-stages.sh
set -euo pipefail
cd "$(dirname "$0")/.."
pt() { echo "results/analysis/n~$1/phi~$2/dgamma~$3/mu~0/damping~0/fabric.json"; }
A="" B="" C=""
for dg in 5e-5 1e-5; do A="$A $(pt 2000 0.58 $dg)"; done
for p in 0.45 0.50 0.54 0.55 0.56 0.59; do for dg in 5e-5 1e-5; do B="$B $(pt 2000 $p $dg)"; done; done
for n in 500 1000 2000; do for p in 0.54 0.56 0.58 0.59 0.61; do
  C="$C results/analysis/n~$n/phi~$p/dgamma~5e-5/mu~0/damping~0/percolation.csv"
done; done
# shellcheck disable=SC2086  # the target lists are meant to split
bash scripts/run-reference.sh $A && bash scripts/run-reference.sh $B && bash scripts/run-reference.sh $C &&
  bash scripts/run-reference.sh
