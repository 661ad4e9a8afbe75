#!/usr/bin/env bash
# Installs what is needed, builds, and runs every test with ctest (unit, golden, e2e), then
# prints one summary line "tests: N passed, N failed, N skipped".
# Usage: bash deploy/test.sh [extra ctest arguments, e.g. -L unit]
#   CI=true                         warnings are errors, CLEARFLOW_REQUIRE_RENDERER defaults to 1,
#                                   and any skipped test fails the run
#   CLEARFLOW_REQUIRE_RENDERER=1    a test that would skip for want of a renderer fails instead
#   CLEARFLOW_SANITIZE=address,undefined
#                                   builds into build-asan/ with ASan + UBSan and runs the same
#                                   suite there (any report halts the test that caused it)
#   CLEARFLOW_FUZZ=1                builds the libFuzzer targets into build-fuzz/ (clang 14) and
#                                   runs `ctest -L fuzz` there: each target replays its regression
#                                   inputs, then fuzzes for CLEARFLOW_FUZZ_SECONDS (default 20)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/deploy/setup.sh" --test-packages
cd "$here"

if [ -n "${CI:-}" ]; then
  export CLEARFLOW_REQUIRE_RENDERER="${CLEARFLOW_REQUIRE_RENDERER:-1}"
fi
build_dir=build
timeout=300
fuzz_args=()
case "${CLEARFLOW_FUZZ:-}" in
  1|ON|on|yes) build_dir="${CLEARFLOW_BUILD_DIR:-build-fuzz}"; fuzz_args=(-L fuzz) ;;
esac
if [ -n "${CLEARFLOW_SANITIZE:-}" ] && [ ${#fuzz_args[@]} -eq 0 ]; then
  build_dir="${CLEARFLOW_BUILD_DIR:-build-asan}"
  timeout=900
  # halt_on_error: the first report fails the test. Leaks inside Mesa's llvmpipe and the
  # system's gRPC are not ours (tests/sanitizers/lsan.supp lists them, each with its reason).
  export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_stack_use_after_return=0:${ASAN_OPTIONS:-}"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
  export LSAN_OPTIONS="suppressions=$here/tests/sanitizers/lsan.supp:print_suppressions=0:${LSAN_OPTIONS:-}"
fi

log="$(mktemp)"
trap 'rm -f "$log"' EXIT
status=0
ctest --test-dir "$build_dir" --output-on-failure -j 2 --timeout "$timeout" "${fuzz_args[@]}" "$@" 2>&1 | tee "$log" ||
  status=$?

# ctest's own summary counts a skipped test as neither passed nor failed; say all three.
total=$(sed -nE 's/.*tests passed, ([0-9]+) tests failed out of ([0-9]+).*/\2/p' "$log" | tail -1)
failed=$(sed -nE 's/.*tests passed, ([0-9]+) tests failed out of ([0-9]+).*/\1/p' "$log" | tail -1)
skipped=$(grep -cE '^[[:space:]]*[0-9]+ - .* \(Skipped\)$' "$log" || true)
total=${total:-0} failed=${failed:-0}
passed=$((total - failed - skipped))
echo "tests: ${passed} passed, ${failed} failed, ${skipped} skipped"
if [ "$total" -eq 0 ]; then
  echo "test.sh: no test ran" >&2
  exit 1
fi
if [ -n "${CI:-}" ] && [ "$skipped" -gt 0 ]; then
  echo "test.sh: ${skipped} test(s) skipped under CI; every test must run here" >&2
  exit 1
fi
exit "$status"
