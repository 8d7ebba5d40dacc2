#!/usr/bin/env bash
# The type stubs of the compiled module, python/graspopt/_core.pyi, for editors and type checkers
# (pybind11-stubgen reads the installed graspopt._core's signatures and docstrings). Run after changing
# the bindings (cpp/python/); tests/test_type_stubs.py fails while the committed stubs differ from these.
#   bash scripts/make-stubs.sh [OUT_DIR]   (default: python, so that the file lands in python/graspopt/)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-python}
python3 -m pybind11_stubgen graspopt._core -o "$out" --exit-code \
  --enum-class-locations 'IkSolver|Objective|ConeApproximation|ContactKind:graspopt._core' \
  --ignore-invalid-expressions '<graspopt\._core\..* object at 0x[0-9a-f]+>'
