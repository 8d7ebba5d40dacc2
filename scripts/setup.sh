#!/usr/bin/env bash
# Install what graspopt needs on Debian 12 and build it; quick when all is there.
#   setup.sh         what the main job (scripts/paper.sh) runs: the C++ libraries
#                    (apt-get), the build tools, numpy, matplotlib and plotly (pip), graspopt,
#                    and example-robot-data (the Allegro hand of examples/allegro-box.toml).
#   setup.sh --test  the same, and the test-only packages (scripts/test.sh).
# graspopt itself: `pip install .`, skipped when the sources are unchanged.
# The Python it installs into: scripts/python-env.sh ($PYTHON, an active virtual environment, the checkout's
# .venv, a new .venv when python3 is externally managed as Debian's is, else python3).
set -euo pipefail
cd "$(dirname "$0")/.."

TEST=0
for arg in "$@"; do
  case "$arg" in
    --test) TEST=1 ;;
    *) echo "setup: unknown option '$arg' (expected: --test, for the test-only packages too)" >&2; exit 2 ;;
  esac
done

. scripts/python-env.sh  # PYTHON, and its bin folder first on PATH
DEBIAN_PACKAGES=(g++ libeigen3-dev liborocos-kdl-dev libfcl-dev libnlopt-cxx-dev libtomlplusplus-dev liburdfdom-dev libassimp-dev libqhull-dev)
command -v cmake >/dev/null 2>&1 || DEBIAN_PACKAGES+=(cmake)
command -v ninja >/dev/null 2>&1 || DEBIAN_PACKAGES+=(ninja-build)
# The C++ tests' framework. (ccache, when installed, is used by every build:
# CMakeLists.txt; a first run pays its small overhead, later ones gain.)
TEST_DEBIAN_PACKAGES=(libgtest-dev)
[ "$TEST" -eq 1 ] && DEBIAN_PACKAGES+=("${TEST_DEBIAN_PACKAGES[@]}")
# pip name:module name. The main job: building graspopt and what its command line imports.
PYTHON_PACKAGES=(numpy:numpy matplotlib:matplotlib plotly:plotly pybind11:pybind11 scikit-build-core:scikit_build_core build:build)
# The tests only: pytest and the independent references the tests check against.
TEST_PACKAGES=(pytest:pytest pytest-xdist:xdist highspy:highspy pin:pinocchio jsonschema:jsonschema hypothesis:hypothesis pybind11-stubgen:pybind11_stubgen)
[ "$TEST" -eq 1 ] && PYTHON_PACKAGES+=("${TEST_PACKAGES[@]}")

install_debian_packages "${DEBIAN_PACKAGES[@]}"  # scripts/python-env.sh

# One interpreter looks every module up without importing it (importing
# matplotlib or pinocchio alone takes a second).
read -r -a need_pip <<<"$("$PYTHON" - "${PYTHON_PACKAGES[@]}" <<'EOF'
import importlib.util, sys
print(" ".join(a.split(":")[0] for a in sys.argv[1:] if importlib.util.find_spec(a.split(":")[1]) is None))
EOF
)"
# example-robot-data: the Allegro hand's URDF for examples/allegro-box.toml (and the tests). Data for the
# example, not a dependency of the library (docs/decisions.md, "The Allegro example's data"), so the main set-up
# installs it too. It ships data and no module: look for its distribution.
if ! "$PYTHON" -c "import importlib.metadata as m; m.distribution('example-robot-data')" 2>/dev/null; then
  need_pip+=(example-robot-data)
fi
if [ ${#need_pip[@]} -gt 0 ]; then
  echo "setup: installing Python packages: ${need_pip[*]}"
  "$PYTHON" -m pip install "${need_pip[@]}"
fi

# Rebuild the Python package only when a source file changed since the last
# install. The build folder is build/module; with --test the same build is
# configured with the C++ tests (ctest --test-dir build/module), which
# scripts/test.sh builds there (only those its tier runs in Release), so the
# core is compiled once for the module and the tests. The stamp says which (a build with the
# tests serves the main job as well), and into which interpreter (its sys.prefix):
# graspopt installed into pyenv's site-packages is not in a venv, and the other way
# round. A stamp written before it named the interpreter ("hash mode") is taken as
# the current one's; graspopt._core must import all the same.
stamp=build/.installed-sources
BUILD_DIR=build/module
MODE=main; [ "$TEST" -eq 1 ] && MODE=test
sources_hash=$(find CMakeLists.txt pyproject.toml cmake cpp python -type f \( -name '*.cpp' -o -name '*.hpp' \
  -o -name '*.py' -o -name '*.txt' -o -name '*.in' -o -name '*.cmake' -o -name '*.toml' -o -name '*.pyi' \) \
  -not -path 'cpp/tests/*' -print0 | sort -z | xargs -0 sha1sum | sha1sum | cut -d' ' -f1)
# One interpreter start: its sys.prefix, then whether graspopt._core imports (1) or not (0).
facts=$("$PYTHON" -c '
import sys
print(sys.prefix, flush=True)
try:
    import graspopt._core
    print(1)
except Exception:
    print(0)' 2>/dev/null) || true
prefix=${facts%%$'\n'*} core_imports=${facts##*$'\n'}
stamp_hash="" stamp_mode="" stamp_prefix=""
[ -f "$stamp" ] && { read -r stamp_hash stamp_mode stamp_prefix <"$stamp" || true; }
stale=0
[ "$stamp_hash" != "$sources_hash" ] && stale=1
[ -n "$stamp_prefix" ] && [ "$stamp_prefix" != "$prefix" ] && stale=1
[ "$MODE" = test ] && [ "$stamp_mode" != test ] && stale=1
[ "$MODE" = test ] && [ ! -f "$BUILD_DIR/CMakeCache.txt" ] && stale=1
[ "$core_imports" = 1 ] || stale=1
if [ "$stale" -eq 1 ]; then
  echo "setup: building and installing graspopt: the C++ core and its Python module (pip install .)."
  echo "       A first build compiles ~20 C++ files, a few minutes; later ones only what changed."
  mkdir -p build
  log=build/pip-install.log
  # pip -v passes on scikit-build-core's steps (***) and Ninja's [done/total]
  # lines; everything else goes only to the log.
  set +e
  TESTS=OFF; [ "$MODE" = test ] && TESTS=ON
  # As many compiles at once as cores (Ninja's own default, cores + 2, only makes them share the cores).
  # --config-settings, not -C: the pip of a venv made by Debian 12's Python is 23.0, older than -C.
  CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)} "$PYTHON" -m pip install -v --no-build-isolation --no-deps \
    --config-settings=build-dir="$BUILD_DIR" --config-settings=cmake.define.GRASPOPT_BUILD_TESTS="$TESTS" . 2>&1 | tee "$log" \
    | grep --line-buffered -E '^[[:space:]]*(\*\*\* |\[[0-9]+/[0-9]+\] )' | sed -u 's/^[[:space:]]*/  /'
  status=${PIPESTATUS[0]}
  set -e
  if [ "$status" -ne 0 ]; then
    echo "setup: building graspopt failed (pip exit status $status); the end of $log:" >&2
    tail -n 40 "$log" >&2
    exit "$status"
  fi
  echo "$sources_hash $MODE $prefix" > "$stamp"
  echo "setup: graspopt installed (full log: $log)"
fi
