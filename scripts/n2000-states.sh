#!/usr/bin/env bash
# Fig. 4's N = 2000 steady states (issue 26), one state at a time, each copied into the
# repository as soon as it exists, so that a session that ends (or a machine that changes) keeps
# every state that finished. Run it in a run directory (a clone of this repository: Snakemake's
# results/ there), give it the repository that keeps the states:
#   scripts/n2000-states.sh DEST [PHI...]
#     DEST   e.g. /path/to/shearjam/validation/n2000/states
#     PHI    densities in the order to run them (default: config/fig4-n2000.yaml's shear.phi)
# SEEDS (default "1 2 3") are run seed-major: every density's seed 1 before any seed 2, so a
# partial run covers every density. Each state is the 5e-5 run to strain 2 and its continuation
# at 1e-5 for 0.2, the DEM's input (config/fig4-n2000.yaml; the same files as
# config/reference.yaml's seeds). Kept: every snapshot of both runs (11 and 6 frames, contacts,
# provenance) and every 400th row of their per-step series (sj-convert --series-every 400, rows at
# the frames kept too: 0.9 MB a state instead of 20 MB; SI Fig. 1 plots them; seeds above 5 their
# last frames only, 0.29 MB: scripts/pack-states.py), as
#   DEST/phi~PHI/seed~S/dgamma~5e-5.h5md and DEST/phi~PHI/seed~S/dgamma~1e-5.h5md
# with the job's wall time appended to DEST/cost.tsv. A state already in DEST is not rerun;
# with REPACK=1 it is converted again from this run directory's full run if that exists (how
# the archive of session 17 got its thinned series: the states before had none).
set -euo pipefail
dest=${1:?usage: scripts/n2000-states.sh DEST [PHI...]}
shift
config=${CONFIG:-config/fig4-n2000.yaml}   # CONFIG=config/reference.yaml for the Table I densities
export PATH="$PWD/bin:$PATH"   # the run directory's tools (sj-convert below; Snakemake adds them too)
if [[ $# -eq 0 ]]; then
  read -r -a phis < <(/usr/bin/python3 -c 'import yaml,sys; print(" ".join(yaml.safe_load(open(sys.argv[1]))["shear"]["phi"]))' "$config")
else
  phis=("$@")
fi
mkdir -p "$dest" logs
[[ -f "$dest/cost.tsv" ]] || printf 'phi\tseed\tseconds\tcommit\n' > "$dest/cost.tsv"
for seed in ${SEEDS:-1 2 3}; do
  for phi in "${phis[@]}"; do
    out="$dest/phi~$phi/seed~$seed"
    state="results/shear/n~2000/phi~$phi/dgamma~%s/mu~0/damping~0/seed~$seed.h5md"
    if [[ -f "$out/dgamma~1e-5.h5md" ]]; then
      if [[ -n ${REPACK:-} ]]; then
        for dg in 5e-5 1e-5; do
          # shellcheck disable=SC2059
          src=$(printf "$state" "$dg")
          [[ -f $src ]] && sj-convert --series-every 400 "$src" -o "$out/dgamma~$dg.h5md" 2>/dev/null \
            && echo "n2000-states: phi $phi seed $seed $dg repacked" >&2
        done
      fi
      continue
    fi
    start=$(date +%s)
    # shellcheck disable=SC2059
    if /usr/bin/snakemake -c1 --configfile "$config" --rerun-triggers mtime --rerun-incomplete \
        -- "$(printf "$state" 1e-5)" > "logs/n2000-states-phi$phi-seed$seed.log" 2>&1; then
      mkdir -p "$out"
      # Seeds above FULL_SEEDS (5) are Fig. 4's extra configurations: each file keeps its last
      # frame (the DEM's input, fig3c's start), as scripts/pack-states.py leaves them.
      frame=()
      (( seed > ${FULL_SEEDS:-5} )) && frame=(--frame -1)
      for dg in 5e-5 1e-5; do
        # shellcheck disable=SC2059
        sj-convert --series-every 400 "${frame[@]}" "$(printf "$state" "$dg")" -o "$out/dgamma~$dg.h5md" 2>/dev/null
      done
      printf '%s\t%s\t%s\t%s\n' "$phi" "$seed" "$(( $(date +%s) - start ))" "$(git rev-parse --short=12 HEAD)" >> "$dest/cost.tsv"
      echo "n2000-states: phi $phi seed $seed done in $(( $(date +%s) - start )) s" >&2
    else
      echo "n2000-states: phi $phi seed $seed failed (logs/n2000-states-phi$phi-seed$seed.log)" >&2
    fi
  done
done
