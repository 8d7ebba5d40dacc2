#!/usr/bin/env bash
# Install what graspopt needs on Debian 12 and build it; quick when all is there.
#   Debian packages (apt-get): the C++ libraries of the design card.
#   Python packages (pip): build tools, numpy, and the test-only references.
#   graspopt itself: `pip install .`, skipped when the sources are unchanged.
set -euo pipefail
cd "$(dirname "$0")/.."

PYTHON=${PYTHON:-python3}
DEBIAN_PACKAGES=(g++ libeigen3-dev liborocos-kdl-dev libfcl-dev libnlopt-cxx-dev liburdfdom-dev libgtest-dev)
command -v cmake >/dev/null 2>&1 || DEBIAN_PACKAGES+=(cmake)
# example-robot-data (test only: the Allegro hand's URDF) ships data, no module: its check is its distribution.
PYTHON_PACKAGES=(numpy pybind11 scikit-build-core pytest highspy pin jsonschema matplotlib example-robot-data)
PYTHON_MODULES=(numpy pybind11 scikit_build_core pytest highspy pinocchio jsonschema matplotlib
  "importlib.metadata; importlib.metadata.distribution('example-robot-data')")

missing=()
for p in "${DEBIAN_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

need_pip=()
for i in "${!PYTHON_MODULES[@]}"; do
  "$PYTHON" -c "import ${PYTHON_MODULES[$i]}" >/dev/null 2>&1 || need_pip+=("${PYTHON_PACKAGES[$i]}")
done
if [ ${#need_pip[@]} -gt 0 ]; then
  echo "setup: installing Python packages: ${need_pip[*]}"
  "$PYTHON" -m pip install -q "${need_pip[@]}"
fi

# Rebuild the Python package only when a source file changed since the last install.
stamp=build/.installed-sources
sources_hash=$(find CMakeLists.txt pyproject.toml cmake cpp python -type f \( -name '*.cpp' -o -name '*.hpp' \
  -o -name '*.py' -o -name '*.txt' -o -name '*.in' -o -name '*.cmake' -o -name '*.toml' -o -name '*.pyi' \) \
  -not -path 'cpp/tests/*' -print0 | sort -z | xargs -0 sha1sum | sha1sum | cut -d' ' -f1)
if [ "$(cat "$stamp" 2>/dev/null)" != "$sources_hash" ] || ! "$PYTHON" -c "import graspopt._core" >/dev/null 2>&1; then
  echo "setup: building and installing graspopt (pip install .)"
  "$PYTHON" -m pip install -q --no-build-isolation --no-deps .
  mkdir -p build && echo "$sources_hash" > "$stamp"
fi
