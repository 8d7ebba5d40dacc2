#!/usr/bin/env bash
# Every test: the C++ tests under ctest (a normal build, one with
# AddressSanitizer + UndefinedBehaviorSanitizer, and the threads' test under
# ThreadSanitizer), then pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --test
JOBS=${JOBS:-$(nproc)}

echo "== C++ tests (Release) =="
# setup.sh --test built them with the module, in build/module; this brings
# them up to date when only cpp/tests changed (which the module's stamp ignores).
cmake --build build/module -j "$JOBS"
ctest --test-dir build/module --output-on-failure -j "$JOBS"

echo "== C++ tests (AddressSanitizer + UndefinedBehaviorSanitizer) =="
# -O1 -g1 (line tables, enough for the sanitizers' reports) compiles in half
# the time of RelWithDebInfo's -O2 -g (49 s against 25 s of CPU for lp.cpp).
SANITIZER_FLAGS=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG")
cmake -S . -B build/asan -DGRASPOPT_BUILD_TESTS=ON "${SANITIZER_FLAGS[@]}" \
  -DGRASPOPT_SANITIZE=address,undefined >/dev/null
cmake --build build/asan -j "$JOBS"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir build/asan --output-on-failure -j "$JOBS"

echo "== C++ threads under ThreadSanitizer =="
cmake -S . -B build/tsan -DGRASPOPT_BUILD_TESTS=ON "${SANITIZER_FLAGS[@]}" \
  -DGRASPOPT_SANITIZE=thread >/dev/null
cmake --build build/tsan -j "$JOBS" --target test_parallel
TSAN_OPTIONS=halt_on_error=1 ctest --test-dir build/tsan --output-on-failure -R '^Parallel\.'

echo "== Python tests =="
python3 -m pytest -q "$@"
