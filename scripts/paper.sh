#!/usr/bin/env bash
# The main job: solve the paper's two examples and the four spatial ones, and
# write their results and figures under results/ (results/paper-case1/,
# results/paper-case2/, results/allegro-box/, results/mug/, results/trifinger-cube/,
# results/franka-pinch/).
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/python-env.sh  # PYTHON (the one setup.sh installs into), its bin folder first on PATH
bash scripts/setup.sh  # what the solves and their figures need; no test-only packages
for case in paper-case1 paper-case2 allegro-box mug trifinger-cube franka-pinch; do
  "$PYTHON" -m graspopt solve "examples/$case.toml" --out "results/$case" "$@"
done
