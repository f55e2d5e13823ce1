#!/usr/bin/env bash
# Configures (once) and builds planecast into BUILD_DIR (default: build). Extra args go to cmake.
# Usage: scripts/build.sh [BUILD_DIR] [-DOPTION=VALUE ...]
# When ccache is installed (bootstrap installs it) every compile goes through it, with paths
# relative to the checkout, so a fresh clone in another folder on the same machine reuses the
# objects of the last build (CI's clean clone included).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
shift || true
launcher=()
if command -v ccache >/dev/null 2>&1; then
  # The settings travel in the launcher, so a plain `cmake --build` (or ninja) uses them too.
  cc="env;CCACHE_BASEDIR=$root;CCACHE_NOHASHDIR=1;CCACHE_MAXSIZE=12G"
  cc+=";CCACHE_SLOPPINESS=include_file_mtime,include_file_ctime,time_macros;ccache"
  launcher=("-DCMAKE_C_COMPILER_LAUNCHER=$cc" "-DCMAKE_CXX_COMPILER_LAUNCHER=$cc")
fi
cmake -S "$root" -B "$build" -G Ninja -DPLANECAST_WERROR=ON "${launcher[@]}" "$@" >/dev/null
cmake --build "$build" --parallel "$(nproc)"
