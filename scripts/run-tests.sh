#!/usr/bin/env bash
# Runs every test: the C++ unit tests (GoogleTest, bin/unit-tests) and the bats suites
# for the tools (tests/*.bats). Each suite runs under a timeout so that a hung tool
# fails instead of hanging CI. Ends with one line "tests: N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
passed=0 failed=0
log=$(mktemp)

echo "== unit tests (bin/unit-tests)"
timeout 900 bin/unit-tests --gtest_brief=1 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
p=$(grep -oP '^\[  PASSED  \] \K[0-9]+' "$log" | tail -1); f=$(grep -oP '^\[  FAILED  \] \K[0-9]+(?= tests?,)' "$log" | tail -1)
passed=$((passed + ${p:-0})); failed=$((failed + ${f:-0}))
[[ $rc -ne 0 && -z "$f" ]] && failed=$((failed + 1)) && echo "unit tests exited $rc"

for suite in tests/*.bats; do
  echo "== $suite"
  timeout 900 bats --tap "$suite" 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
  p=$(grep -c '^ok ' "$log"); f=$(grep -c '^not ok ' "$log")
  passed=$((passed + p)); failed=$((failed + f))
  [[ $rc -ne 0 && $f -eq 0 ]] && failed=$((failed + 1)) && echo "$suite exited $rc"
done
rm -f "$log"
echo "tests: $passed passed, $failed failed"
[[ $failed -eq 0 ]]
