#!/usr/bin/env bash
# README command two: install what is missing, build, and run every test: once in a normal
# build, then the libFuzzer targets for a bounded time, then once under AddressSanitizer +
# UndefinedBehaviorSanitizer (fast tests). Idempotent. Prints each stage's wall time
# (`== stage NAME: N s`) and the total.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=$(nproc)
t_start=$SECONDS
t_stage=$SECONDS
stage() {  # ends the running stage: prints its time
  echo "== stage $1: $((SECONDS - t_stage)) s"
  t_stage=$SECONDS
}
# ctest starts the longest tests first when it knows their costs (BUILD/Testing/Temporary/
# CTestCostData.txt, written by every run). A clean clone has none: seed it from the committed
# per-test seconds, testing/ctest-costs/{release,asan}.txt. Refresh them after a run with
#   awk '/^---/{exit} NF==3{printf "%s 1 %.2f\n",$1,$3}' build/Testing/Temporary/CTestCostData.txt \
#     | sort >testing/ctest-costs/release.txt && echo --- >>testing/ctest-costs/release.txt
# (build-asan → asan.txt). A test missing from the file only starts later; none is skipped.
seed_costs() {
  local dir="$1/Testing/Temporary"
  if [ ! -s "$dir/CTestCostData.txt" ] && [ -f "$2" ]; then
    mkdir -p "$dir"
    cp "$2" "$dir/CTestCostData.txt"
  fi
}
"$root/scripts/bootstrap.sh"
stage bootstrap

echo "== build (Release, -Werror)"
"$root/scripts/build.sh" "$root/build"
stage "build Release"
echo "== tests (Release)"
seed_costs "$root/build" "$root/testing/ctest-costs/release.txt"
ctest --test-dir "$root/build" --output-on-failure --parallel "$jobs" --timeout 900
stage "tests Release"

echo "== fuzz (libFuzzer, clang, ASan + UBSan: ${FUZZ_SECONDS:-30} s per target)"
FUZZ_SECONDS=${FUZZ_SECONDS:-30} "$root/scripts/fuzz.sh"
stage fuzz

echo "== build (ASan + UBSan)"
# Only what CI runs there: no benchmarks, no Python module, no slow-test binaries.
"$root/scripts/build.sh" "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPLANECAST_SANITIZE="address;undefined" -DPLANECAST_BUILD_BENCHMARKS=OFF \
  -DPLANECAST_BUILD_PYTHON=OFF -DPLANECAST_BUILD_SLOW_TESTS=OFF
stage "build ASan"
echo "== tests (ASan + UBSan, label fast)"
seed_costs "$root/build-asan" "$root/testing/ctest-costs/asan.txt"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$root/build-asan" --output-on-failure --parallel "$jobs" -L fast --timeout 900
stage "tests ASan"
echo "== total: $((SECONDS - t_start)) s"
