#!/usr/bin/env bash
# Runs every benchmark script in bench/ and prints their Markdown reports.
set -euo pipefail
cd "$(dirname "$0")"
for b in bench-*.sh; do bash "$b"; echo; done
/usr/bin/python3 bench-aqs.py
