#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan, tree build-fuzz/) and runs each from its seed
# corpus for a bounded time. A crash, sanitizer report, leak or hang (> 10 s on one input) fails
# the run, and the input that did it is kept in build-fuzz/artifacts/.
# Usage: scripts/fuzz.sh [HOURS]      a long campaign: HOURS per target (e.g. 0.5)
#        FUZZ_SECONDS=N scripts/fuzz.sh   N seconds per target (CI: 30)
# Without HOURS the presets target (small grammar, saturates fast) runs at most 20 s.
# FUZZ_JOBS=N runs N targets at a time (default: nproc), each for its full time.
# Prints one line per target: executions, executions/s, corpus size, coverage (edges, features).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD:-"$root/build-fuzz"}
if [ $# -ge 1 ]; then
  seconds=$(awk -v h="$1" 'BEGIN { if (h + 0 <= 0) exit 1; printf "%d", h * 3600 }') ||
    { echo "fuzz.sh: HOURS must be a positive number, got '$1'" >&2; exit 2; }
else
  seconds=${FUZZ_SECONDS:-60}
fi
shared="$root/../shared/dicom"

launcher=()
if command -v ccache >/dev/null 2>&1; then
  cc="env;CCACHE_BASEDIR=$root;CCACHE_NOHASHDIR=1;ccache"
  launcher=("-DCMAKE_C_COMPILER_LAUNCHER=$cc" "-DCMAKE_CXX_COMPILER_LAUNCHER=$cc")
fi
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPLANECAST_FUZZ=ON -DPLANECAST_BUILD_BENCHMARKS=OFF \
  "${launcher[@]}" >/dev/null
targets=(dicom scene tf presets)
cmake --build "$build" --parallel "$(nproc)" --target "${targets[@]/#/planecast_fuzz_}"

mkdir -p "$build/artifacts"
# Runs target $1 for its time; leaves its log in fuzz-$1.log and ok/FAILED in fuzz-$1.result.
run_target() {
  local t=$1 corpus="$build/corpus/$1"   # the corpus grows across runs; the seeds are read-only
  mkdir -p "$corpus"
  local seeds=() dict=()
  [ -d "$root/testing/fuzz/corpus/$t" ] && seeds+=("$root/testing/fuzz/corpus/$t")
  case $t in
    dicom) [ -d "$shared" ] && seeds+=("$shared"); dict=(-dict="$root/testing/fuzz/dicom.dict") ;;
    scene | tf) dict=(-dict="$root/testing/fuzz/json.dict") ;;
    presets) dict=(-dict="$root/testing/fuzz/xml.dict") ;;
  esac
  # One allocation may exceed the 2 GB RSS limit without using it: DCMTK reads a deflated file's
  # values whole (the inflating stream cannot seek), allocating an element's declared length
  # (a 32-bit field, so < 4 GiB, nothrow, untouched past the bytes that are there) before it finds
  # the stream short (corpus/dicom/deflate-bogus-length.dcm: planecast-scan says "not readable as
  # DICOM (Invalid stream)" at 10 MB peak RSS). The RSS limit still catches memory really used.
  local result=FAILED
  if ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$build/bin/planecast_fuzz_$t" "$corpus" "${seeds[@]}" "${dict[@]}" \
    -max_total_time="$(run_seconds "$t")" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=4100 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$t-" >"$build/fuzz-$t.log" 2>&1; then
    result=ok
  fi
  echo "$result" >"$build/fuzz-$t.result"
}
run_seconds() {
  if [ "$hours_given" = 0 ] && [ "$1" = presets ] && [ "$seconds" -gt 20 ]; then echo 20
  else echo "$seconds"; fi
}
# One line per target once it is done
report() {
  local t=$1 log="$build/fuzz-$1.log" result
  result=$(cat "$build/fuzz-$t.result" 2>/dev/null || echo FAILED)
  local runs rate cov files
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -Eo 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1)
  files=$(find "$build/corpus/$t" -type f | wc -l)
  echo "fuzz $t: $result, ${runs:-?} inputs in $(run_seconds "$t") s (${rate:-?}/s), corpus $files files, ${cov:-cov ?}"
  if [ "$result" != ok ]; then
    grep -E 'ERROR|SUMMARY|Test unit written' "$log" | head -5 >&2
    return 1
  fi
}
# FUZZ_JOBS targets at a time (default: the number of cores), each for its full time: libFuzzer
# runs one process per target, so two cores run two targets in the wall time of one.
hours_given=$(($# >= 1 ? 1 : 0))
jobs=${FUZZ_JOBS:-$(nproc)}
status=0
for ((i = 0; i < ${#targets[@]}; i += jobs)); do
  batch=("${targets[@]:i:jobs}")
  for t in "${batch[@]}"; do rm -f "$build/fuzz-$t.result"; run_target "$t" & done
  wait
  for t in "${batch[@]}"; do report "$t" || status=1; done
done
exit $status
