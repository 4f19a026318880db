#!/bin/bash
# Every input of validation/n2000/z_offset.csv, then the table itself (issue 28: no hand-made
# numbers). Run in a run directory (a clone of the repository with bin/ built); DEST is the
# archive of N = 2000 states (validation/n2000/states of the repository that keeps them):
#   bench/z_offset_runs.sh DEST OUT.csv
# 1. the Table I densities' seeds 4-5 at 0.50, 0.54, 0.56 into DEST (skipped where present);
# 2. Snakemake with config/reference.yaml: the 0.58 full runs at d_gamma = 2.5e-5, 1e-4, 2e-4,
#    the 5e-5 and 1e-5 states of seeds 1-5 (restored from the archive where it has them), the
#    0.58 refinements to 5e-7, 5e-9, 5e-12;
# 3. the ladder rung 2.5e-6 at 0.58 and 0.54 (bench/dgamma-ladder.sh);
# 4. bench/z_offset.py on the directory.
# About 1 core-hour on this 2-core machine (session 19: 48 min of wall time, another lane beside).
set -euo pipefail
dest=${1:?usage: bench/z_offset_runs.sh DEST OUT.csv} out=${2:?usage: bench/z_offset_runs.sh DEST OUT.csv}
export PATH="$PWD/bin:$PATH"
mkdir -p logs
CONFIG=config/reference.yaml SEEDS="4 5" scripts/n2000-states.sh "$dest" 0.54 0.50 0.56
t=()
for s in 1 2 3 4 5; do
  for dg in 2.5e-5 1e-4 2e-4; do t+=("results/shear/n~2000/phi~0.58/dgamma~$dg/mu~0/damping~0/seed~$s.h5md"); done
  for p in 0.50 0.54 0.56 0.58 0.59; do t+=("results/shear/n~2000/phi~$p/dgamma~5e-5/mu~0/damping~0/seed~$s.h5md"); done
  for p in 0.54 0.58; do t+=("results/shear/n~2000/phi~$p/dgamma~1e-5/mu~0/damping~0/seed~$s.h5md"); done
  for dg in 5e-7 5e-9 5e-12; do t+=("results/refine/n~2000/phi~0.58/dgamma~5e-5/mu~0/damping~0/seed~$s/dg~$dg.h5md"); done
done
/usr/bin/snakemake -c1 --configfile config/reference.yaml --rerun-triggers mtime --rerun-incomplete -- "${t[@]}" \
  > logs/z_offset_runs-snakemake.log 2>&1
for p in 0.58 0.54; do bench/dgamma-ladder.sh results "$p"; done
/usr/bin/python3 bench/z_offset.py results "$out" --phi 0.58 0.54 --tol-only 0.50 0.56 0.59
