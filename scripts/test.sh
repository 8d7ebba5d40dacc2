#!/usr/bin/env bash
# Every test: the C++ tests under ctest (a normal build, one with
# AddressSanitizer + UndefinedBehaviorSanitizer, and the threads' test under
# ThreadSanitizer), then pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --test
JOBS=${JOBS:-$(nproc)}

echo "== C++ tests (Release) =="
cmake -S . -B build/cpp -DGRASPOPT_BUILD_TESTS=ON -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build/cpp -j "$JOBS"
ctest --test-dir build/cpp --output-on-failure -j "$JOBS"

echo "== C++ tests (AddressSanitizer + UndefinedBehaviorSanitizer) =="
cmake -S . -B build/asan -DGRASPOPT_BUILD_TESTS=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGRASPOPT_SANITIZE=address,undefined >/dev/null
cmake --build build/asan -j "$JOBS"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir build/asan --output-on-failure -j "$JOBS"

echo "== C++ threads under ThreadSanitizer =="
cmake -S . -B build/tsan -DGRASPOPT_BUILD_TESTS=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGRASPOPT_SANITIZE=thread >/dev/null
cmake --build build/tsan -j "$JOBS" --target test_parallel
TSAN_OPTIONS=halt_on_error=1 ctest --test-dir build/tsan --output-on-failure -R '^Parallel\.'

echo "== Python tests =="
python3 -m pytest -q "$@"
