#!/usr/bin/env bash
# Byte comparison of planecast-render outputs, OLD binary against NEW, for the render library's
# restructuring (docs/render.md, "Byte comparison"): several hundred scenes over every mode,
# projection, sampler, step mode, stride, classification, effect and a camera inside, on
# synthetic volumes written under WORK (default build/render-bytecmp). Prints
# `N identical, M refused identically, K differ`; exit 1 when any differ.
# Usage: scripts/render-bytecmp.sh OLD_planecast-render NEW_planecast-render [WORK] [--jobs N]
# OLD is typically main's binary, e.g. built once into build-main-ref from `git archive main`.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
if [[ $# -lt 2 || $1 == --help || $1 == -h ]]; then
  sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'
  [[ $# -ge 1 && ($1 == --help || $1 == -h) ]] && exit 0 || exit 2
fi
old=$1 new=$2
shift 2
work="$root/build/render-bytecmp"
if [[ $# -gt 0 && $1 != --* ]]; then work=$1; shift; fi
exec python3 "$root/scripts/render_bytecmp.py" "$old" "$new" "$work" "$@"
