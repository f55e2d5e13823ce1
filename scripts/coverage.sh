#!/usr/bin/env bash
# Line coverage per library (issue 14, docs/reliability.md): a gcov build (GCC --coverage, tree
# build-coverage/), the fast tests (ctest -L fast, or the LABEL given), then one gcovr table with
# a row per library (libs/<lib>/src and its include/) and apps/. Third-party code, tests and
# generated files are excluded. Prints the table and writes build-coverage/coverage.txt.
# Usage: scripts/coverage.sh [LABEL]        LABEL: fast (default), slow or all
#        COVERAGE_BUILD=DIR scripts/coverage.sh
#        COVERAGE_TARGETS="planecast_core_tests planecast_render_tests" scripts/coverage.sh
#            only those test binaries (built and run directly): a quicker partial table
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${COVERAGE_BUILD:-"$root/build-coverage"}
label=${1:-fast}
jobs=${COVERAGE_JOBS:-$(nproc)}
command -v gcovr >/dev/null || { echo "coverage.sh: gcovr missing (scripts/bootstrap.sh installs it)" >&2; exit 2; }
launcher=()
if command -v ccache >/dev/null 2>&1; then
  cc="env;CCACHE_BASEDIR=$root;CCACHE_NOHASHDIR=1;CCACHE_MAXSIZE=12G;ccache"
  launcher=("-DCMAKE_C_COMPILER_LAUNCHER=$cc" "-DCMAKE_CXX_COMPILER_LAUNCHER=$cc")
fi
# -O0 keeps line counts honest (inlined lines are attributed to their own file either way).
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DPLANECAST_WERROR=ON \
  -DCMAKE_CXX_FLAGS="--coverage -O0" -DCMAKE_C_FLAGS="--coverage -O0" \
  -DCMAKE_EXE_LINKER_FLAGS=--coverage -DPLANECAST_BUILD_BENCHMARKS=OFF \
  -DPLANECAST_BUILD_PYTHON=OFF "${launcher[@]}" >/dev/null
targets=()
[ -n "${COVERAGE_TARGETS:-}" ] && read -r -a targets <<<"$COVERAGE_TARGETS"
cmake --build "$build" --parallel "$jobs" ${targets[@]:+--target "${targets[@]}"} -- -l "$((jobs + 1))"
find "$build" -name '*.gcda' -delete
if [ ${#targets[@]} -gt 0 ]; then
  : >"$build/ctest.log"
  for t in "${targets[@]}"; do
    (cd "$build" && "$build/bin/$t" --gtest_brief=1) >>"$build/ctest.log" 2>&1 ||
      echo "coverage.sh: $t failed (coverage still reported)" >&2
  done
  grep -E "tests? from .* ran" "$build/ctest.log"
else
  labels=()
  [ "$label" = all ] || labels=(-L "$label")
  ctest --test-dir "$build" "${labels[@]}" --parallel "$jobs" --timeout 900 >"$build/ctest.log" 2>&1 ||
    echo "coverage.sh: some tests failed (coverage still reported; see $build/ctest.log)" >&2
  grep -E "tests passed|tests failed" "$build/ctest.log" | tail -1
fi
# One row per library: gcovr's per-file table summed by the top two path components.
gcovr --root "$root" --object-directory "$build" --filter "$root/libs/" --filter "$root/apps/" \
  --exclude '.*/test/.*' --exclude '.*/bench/.*' --gcov-executable gcov-12 \
  --gcov-ignore-parse-errors -j "$jobs" --csv --output "$build/coverage.csv" >/dev/null 2>&1
# (POSIX awk: no asorti; rows sorted by sort)
{
  printf "| %-14s | %7s | %7s | %6s |\n" target lines covered "line %"
  printf "|%s|%s|%s|%s|\n" ---------------- --------- --------- --------
  awk -F, 'NR > 1 {
      split($1, p, "/"); key = (p[1] == "apps") ? "apps" : p[1] "/" p[2]
      total[key] += $2; covered[key] += $3
    }
    END { for (k in total) printf "| %-14s | %7d | %7d | %5.1f%% |\n", k, total[k], covered[k], 100 * covered[k] / total[k] }' \
    "$build/coverage.csv" | sort
  awk -F, 'NR > 1 { all += $2; hit += $3 }
    END { printf "| %-14s | %7d | %7d | %5.1f%% |\n", "total", all, hit, all ? 100 * hit / all : 0 }' \
    "$build/coverage.csv"
} | tee "$build/coverage.txt"
