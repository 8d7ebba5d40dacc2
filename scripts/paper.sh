#!/usr/bin/env bash
# The main job: solve the paper's two examples and write their results and
# figures under results/ (results/paper-case1/, results/paper-case2/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh  # what the solve and its figures need; no test-only packages
for case in paper-case1 paper-case2; do
  python3 -m graspopt solve "examples/$case.toml" --out "results/$case" "$@"
done
