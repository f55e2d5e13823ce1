#!/usr/bin/env bash
# Configures (once) and builds planecast into BUILD_DIR (default: build). Extra args go to cmake.
# Usage: scripts/build.sh [BUILD_DIR] [-DOPTION=VALUE ...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
shift || true
cmake -S "$root" -B "$build" -G Ninja -DPLANECAST_WERROR=ON "$@" >/dev/null
cmake --build "$build" --parallel "$(nproc)"
