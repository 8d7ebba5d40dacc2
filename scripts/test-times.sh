#!/usr/bin/env bash
# Where the test run's time went, from what the last `bash scripts/test.sh` left in build/: each build's
# compile time by file (ninja's .ninja_log: wall seconds per step, with -j2 steps overlap), the slowest C++
# tests by build (ctest's own record of each test's last time) and the slowest Python tests (pytest
# --durations, kept in build/pytest.log). The stages' own times are printed by test.sh at its end.
#   scripts/test-times.sh [N]    the N slowest of each (default 20)
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-20}

for build in module asan tsan; do
  log=build/$build/.ninja_log
  [ -f "$log" ] || continue
  echo "== build/$build: compile and link steps, seconds (the $N slowest; sum over every step) =="
  # .ninja_log v5: start ms, end ms, mtime, output, hash; a rebuilt output appears again: keep its last line.
  awk 'NR > 1 { t[$4] = ($2 - $1) / 1000 } END { for (o in t) { printf "%7.1f  %s\n", t[o], o; s += t[o] } printf "%7.1f  (sum)\n", s }' "$log" \
    | sort -rn | sed -n "1,$((N + 1))p"
done

for build in module asan tsan; do
  cost=build/$build/Testing/Temporary/CTestCostData.txt
  [ -f "$cost" ] || continue
  echo "== build/$build: the $N slowest C++ tests, seconds (last run) =="
  # CTestCostData.txt: "name runs average-seconds" lines, then a "---" line and the failed tests.
  awk '/^---/ { exit } NF == 3 { printf "%7.2f  %s\n", $3, $1 }' "$cost" | sort -rn | head -n "$N"
done

if [ -f build/pytest.log ]; then
  echo "== pytest: the slowest tests (build/pytest.log) =="
  sed -n '/slowest .*durations/,/^$/p' build/pytest.log | sed '1d' | head -n "$N"
fi
