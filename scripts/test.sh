#!/usr/bin/env bash
# Every test, in two tiers (README, "Tests").
#   test.sh [PYTEST ARGS]         the default tier (what CI runs): the C++ tests under ctest (every one under
#                                 AddressSanitizer + UndefinedBehaviorSanitizer but the slowest there, which
#                                 run in the module's Release build; the thread team under ThreadSanitizer),
#                                 then pytest; every sweep and fuzzer with a fixed, derandomized sample.
#   test.sh --long [PYTEST ARGS]  the long tier: the sweeps' and fuzzers' full budgets (GRASPOPT_LONG=1), in
#                                 every C++ test of the module's build and in pytest (`pytest --long`), the
#                                 slowest C++ tests under ASan + UBSan (ASAN_LONG, below), and the threaded
#                                 search under ThreadSanitizer.
# Each stage's time is printed at the end, also when a stage fails.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/python-env.sh  # PYTHON (the one setup.sh installs into), its bin folder first on PATH

LONG=0
PYTEST_ARGS=()
for arg in "$@"; do
  case "$arg" in
    --long) LONG=1 ;;
    *) PYTEST_ARGS+=("$arg") ;;
  esac
done
JOBS=${JOBS:-$(nproc)}
export CMAKE_GENERATOR=${CMAKE_GENERATOR:-Ninja}  # setup.sh installs it; its .ninja_log times each compile

# The C++ tests that take longest under AddressSanitizer (20-25 s each there, 1-3 s in the Release build,
# which runs them in the default tier instead): under ASan in the long tier only. Their code paths are run
# under ASan by the default tier's other tests (refinement, the spatial step 1, the tallies). Every other
# C++ test runs under ASan + UBSan in the default tier, and in the Release build too in the long tier.
ASAN_LONG='^(Refine\.CobylaAgainstSlsqp|Refine\.PaperCasesImproveAndVerify|Step1\.SolveTallyMatchesEvaluateOfEachCandidate|SpatialStep1\.EmbeddedPaperCase[12]GivesThePlanarAnswer)$'

STAGES=()
START=$(date +%s)
stage() {  # stage NAME COMMAND...: run it, and keep its time for the summary (set -e does not reach
           # into COMMAND when it is a function: chain its steps with &&)
  local name=$1 t0 status=0
  shift
  echo "== $name =="
  t0=$(date +%s)
  "$@" || status=$?
  STAGES+=("$(printf '%6ds  %s' "$(($(date +%s) - t0))" "$name")")
  return "$status"
}
summary() {
  echo
  echo "== Time by stage ($([ "$LONG" -eq 1 ] && echo long || echo default) tier) =="
  for s in "${STAGES[@]}"; do echo "$s"; done
  printf '%6ds  total\n' "$(($(date +%s) - START))"
}
trap summary EXIT

stage "set-up and the build of the module" bash scripts/setup.sh --test
# setup.sh --test configured build/module with the C++ tests; they are built there here (also when only
# cpp/tests changed, which the module's stamp ignores). The default tier runs in Release only what it
# leaves out under ASan (RELEASE_ONLY) and the consumer project; the long tier every test (graspopt_tests).
RELEASE_ONLY_TARGETS=(test_refine test_step1 test_spatial_step1)  # where the ASAN_LONG tests are
if [ "$LONG" -eq 1 ]; then
  stage "C++ tests: build (Release)" cmake --build build/module -j "$JOBS" --target graspopt_tests
else
  stage "C++ tests: build (Release)" cmake --build build/module -j "$JOBS" --target "${RELEASE_ONLY_TARGETS[@]}"
fi

# The sanitizer builds: the library at -O1 -g1 (line tables, enough for the
# sanitizers' reports; half the compile time of RelWithDebInfo's -O2 -g), the
# tests' own sources at -O0 (cpp/tests/CMakeLists.txt).
sanitized_build() {  # sanitized_build DIR SANITIZERS OPTIMISATION [CMAKE --build ARGS]
  cmake -S . -B "$1" -DGRASPOPT_BUILD_TESTS=ON -DGRASPOPT_SANITIZE="$2" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$3 -g1 -DNDEBUG" >/dev/null &&
    cmake --build "$1" -j "$JOBS" "${@:4}"
}

if [ "$LONG" -eq 1 ]; then
  export GRASPOPT_LONG=1
  stage "C++ tests, full budgets (Release)" ctest --test-dir build/module --output-on-failure -j "$JOBS"
  stage "C++ tests: build (AddressSanitizer + UndefinedBehaviorSanitizer)" sanitized_build build/asan address,undefined -O1
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    stage "C++ tests, the slowest under ASan + UBSan" ctest --test-dir build/asan --output-on-failure -j "$JOBS" -R "$ASAN_LONG"
  stage "C++ threads and the threaded search: build (ThreadSanitizer)" sanitized_build build/tsan thread -O1 \
    --target test_thread_team test_parallel
  TSAN_OPTIONS=halt_on_error=1 \
    stage "C++ threads and the threaded search (ThreadSanitizer)" ctest --test-dir build/tsan --output-on-failure -R '^Parallel\.'
  stage "Python tests, long tier" "$PYTHON" -m pytest -q -n "$JOBS" --long --durations=20 "${PYTEST_ARGS[@]}"
  exit 0
fi

stage "C++ tests (Release): the slowest under ASan, and the consumer project" \
  ctest --test-dir build/module --output-on-failure -j "$JOBS" -R "$ASAN_LONG|^consumer_project\$"

stage "C++ tests: build (AddressSanitizer + UndefinedBehaviorSanitizer)" sanitized_build build/asan address,undefined -O1
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  stage "C++ tests (AddressSanitizer + UndefinedBehaviorSanitizer)" ctest --test-dir build/asan --output-on-failure -j "$JOBS" -E "$ASAN_LONG"

# The thread team under ThreadSanitizer: parallel.cpp alone (the threaded search under TSan, which needs the
# whole library built a third time, is the long tier's).
stage "C++ thread team: build (ThreadSanitizer)" sanitized_build build/tsan thread -O1 --target test_thread_team
TSAN_OPTIONS=halt_on_error=1 \
  stage "C++ thread team (ThreadSanitizer)" ctest --test-dir build/tsan --output-on-failure -R '^Parallel\.'

# On every core (pytest-xdist: one worker process per core, tests handed out as workers free up); the 20
# slowest tests are listed at the end (and kept in build/pytest.log for scripts/test-times.sh).
stage "Python tests" bash -c 'set -o pipefail; "$PYTHON" -m pytest -q -n "$0" --durations=20 "$@" 2>&1 | tee build/pytest.log' "$JOBS" "${PYTEST_ARGS[@]}"
