#!/usr/bin/env bash
# The reference study at the paper's size (config/reference.yaml, issue 16), run to completion
# on one machine over several sessions: Snakemake resumes where it stopped. Outputs that
# exist are never remade because a rule's code or a tool changed (--rerun-triggers mtime):
# rerunning a finished state is hours of work, and each file records the tool version,
# parameters and seed that made it.
#   scripts/run-reference.sh                  # everything (cores: $CORES, default 2)
#   scripts/run-reference.sh TARGET...        # only these targets and their ancestors
#   scripts/run-reference.sh --collect        # copy the small results to validation/n2000/
#   scripts/run-reference.sh --collect --merge  # the same for a run directory that holds part of
#                                               # the study: keeps the rows it does not redo
set -euo pipefail
cd "$(dirname "$0")/.."
cores=${CORES:-2}
if [[ "${1:-}" == "--collect" ]]; then
  shift
  exec /usr/bin/python3 scripts/collect_reference.py "$@" results validation/n2000
fi
bash scripts/install-deps.sh
make --no-print-directory -j"$cores" all
# Each invocation appends start, end, cores, commit and exit code to logs/reference-runs.tsv
# (the wall time of the study is the sum of these; collect_reference.py reports it).
mkdir -p logs
# A session that ended by a kill leaves Snakemake's lock behind; remove it when no Snakemake
# of this directory is running (two at once would write the same files).
if [[ -d .snakemake/locks ]] && [[ -n "$(ls -A .snakemake/locks)" ]]; then
  if pgrep -f "snakemake.*--configfile config/reference.yaml" | grep -qv "^$$\$"; then
    echo "run-reference: another reference run is active in $PWD; not starting a second" >&2
    exit 1
  fi
  /usr/bin/snakemake --configfile config/reference.yaml --unlock >/dev/null
fi
start=$(date +%s) rc=0
trap 'printf "%s\t%s\t%s\t%s\t%s\n" "$start" "$(date +%s)" "$cores" "$(git rev-parse --short=12 HEAD)" "$rc" >> logs/reference-runs.tsv' EXIT
/usr/bin/snakemake -c"$cores" --configfile config/reference.yaml --rerun-triggers mtime \
  --rerun-incomplete --keep-going "$@" || rc=$?
echo "run-reference: this invocation took $(( $(date +%s) - start )) s (exit $rc)" >&2
exit $rc
