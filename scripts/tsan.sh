#!/usr/bin/env bash
# ThreadSanitizer build of the fast tests that use threads (issue 14 point 4, docs/reliability.md):
# core::parallel_for and the progress counter, the parallel DICOM header scan and pixel decode,
# the renderer's tiles (1 vs 2 threads, every effect), the resampler (ITK's filters on our
# threads). GCC 12's -fsanitize=thread (ITK's headers refuse clang, STYLE §2, so clang could not
# build libs/volume), tree build-tsan/, only the test targets below. Any report fails the run
# (halt_on_error, exit code 66). The cohort pool runs processes, not threads: nothing to race.
# testing/tsan.supp: races inside ITK's own thread pool (uninstrumented system library) only.
# Usage: scripts/tsan.sh            build (ccache) + run; prints one summary line
#        TSAN_BUILD=DIR scripts/tsan.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${TSAN_BUILD:-"$root/build-tsan"}
jobs=${TSAN_JOBS:-$(nproc)}
tests=(planecast_core_tests planecast_dicom_tests planecast_render_tests planecast_volume_tests)
start=$(date +%s)
launcher=()
if command -v ccache >/dev/null 2>&1; then
  cc="env;CCACHE_BASEDIR=$root;CCACHE_NOHASHDIR=1;CCACHE_MAXSIZE=12G"
  cc+=";CCACHE_SLOPPINESS=include_file_mtime,include_file_ctime,time_macros;ccache"
  launcher=("-DCMAKE_C_COMPILER_LAUNCHER=$cc" "-DCMAKE_CXX_COMPILER_LAUNCHER=$cc")
fi
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPLANECAST_WERROR=ON \
  -DPLANECAST_SANITIZE=thread -DPLANECAST_BUILD_BENCHMARKS=OFF -DPLANECAST_BUILD_PYTHON=OFF \
  "${launcher[@]}" >/dev/null
cmake --build "$build" --parallel "$jobs" --target "${tests[@]}" -- -l "$((jobs + 1))"
built=$(date +%s)
# Each binary is the module's fast tests (the slow ones are separate binaries); run directly, so
# exactly these tests run, each binary on its own (TSan needs the cores).
log="$build/tsan.log"
: >"$log"
status=0
passed=0
for t in "${tests[@]}"; do
  if (cd "$build" && TSAN_OPTIONS="halt_on_error=1:exitcode=66:second_deadlock_stack=1:print_suppressions=1:suppressions=$root/testing/tsan.supp" \
      "$build/bin/$t" --gtest_brief=1) >>"$log" 2>&1; then
    passed=$((passed + 1))
  else
    status=1
    echo "tsan: $t FAILED (see $log)" >&2
  fi
done
reports=$(grep -c "WARNING: ThreadSanitizer" "$log" || true)
suppressed=$(grep -Eo "ThreadSanitizer: Matched [0-9]+ suppressions" "$log" | wc -l)
ran=$(grep -Eo '[0-9]+ tests? from [0-9]+ test suites? ran' "$log" | awk '{n += $1} END {print n + 0}')
echo "tsan: ${passed}/${#tests[@]} binaries passed, ${ran} tests, ${reports} ThreadSanitizer reports (suppressed ITK-pool matches in ${suppressed} binaries); build $((built - start)) s, tests $(($(date +%s) - built)) s"
[ "$status" -eq 0 ] || grep -E "WARNING: ThreadSanitizer|SUMMARY|FAILED" "$log" | head -20 >&2
exit $status
