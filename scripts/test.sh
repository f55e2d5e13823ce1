#!/usr/bin/env bash
# README command two: install what is missing, build, and run every test: once in a normal
# build, then the libFuzzer targets for a bounded time, then once under AddressSanitizer +
# UndefinedBehaviorSanitizer (fast tests). Idempotent.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=$(nproc)
"$root/scripts/bootstrap.sh"

echo "== build (Release, -Werror)"
"$root/scripts/build.sh" "$root/build"
echo "== tests (Release)"
ctest --test-dir "$root/build" --output-on-failure --parallel "$jobs" --timeout 900

echo "== fuzz (libFuzzer, clang, ASan + UBSan: ${FUZZ_SECONDS:-30} s per target)"
FUZZ_SECONDS=${FUZZ_SECONDS:-30} "$root/scripts/fuzz.sh"

echo "== build (ASan + UBSan)"
"$root/scripts/build.sh" "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPLANECAST_SANITIZE="address;undefined" -DPLANECAST_BUILD_BENCHMARKS=OFF \
  -DPLANECAST_BUILD_PYTHON=OFF
echo "== tests (ASan + UBSan, label fast)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir "$root/build-asan" --output-on-failure --parallel "$jobs" -L fast --timeout 900
