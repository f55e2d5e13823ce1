#!/usr/bin/env bash
# Regenerates every table and plot of docs/results.md from scratch: the paper's head and heart
# workloads (planecast-phantom -> planecast-import), one real CT series from ../shared/dicom
# (planecast-import -> planecast-resample), then planecast-bench on each. About 15 minutes on
# 2 cores. Usage: scripts/results.sh [BUILD_DIR] [OUT_DIR]   (REPEAT=3 by default)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
out=${2:-"$build/results"}
bin="$build/bin"
repeat=${REPEAT:-3}
shared=${PLANECAST_SHARED_DIR:-"$root/../shared"}

cmake --build "$build" --target planecast-phantom planecast-import planecast-resample \
  planecast-bench -j2
mkdir -p "$out/data"
data="$out/data"
# Timings depend on what else runs: record the machine and its load next to the results
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores"
  echo "load at start: $(cut -d' ' -f1-3 /proc/loadavg)"
} > "$out/machine.txt"

# Workloads: the paper's Table 1 sizes as phantom DICOM studies, imported like a scan
for w in head-paper heart-paper; do
  if [ ! -f "$data/$w.nrrd" ]; then
    "$bin/planecast-phantom" --scene "$root/data-synthetic/scenes/$w.json" --out "$data/$w-dicom" --force
    "$bin/planecast-import" "$data/$w-dicom" --out "$data/$w.nrrd"
  fi
done
real="$shared/dicom/ct_philips_head_study_mixed_localizer"
have_real=0
if [ -d "$real" ]; then
  have_real=1
  if [ ! -f "$data/real-head.nrrd" ]; then
    "$bin/planecast-import" "$real" --series 0 --out "$data/real-head-stack.nrrd"
    "$bin/planecast-resample" "$data/real-head-stack.nrrd" --out "$data/real-head.nrrd"
  fi
fi

# Render scenes: oblique view (azimuth 30, elevation 20), 512 x 512, bone TF for heads,
# cardiac TF for the heart (SPEC §8)
scene() {  # name volume tf
  cat > "$data/$1.json" <<JSON
{ "volume": "$2", "camera": {"view": "anterior", "azimuth": 30, "elevation": 20},
  "image": {"width": 512, "height": 512}, "transfer_function": "$3" }
JSON
}
scene head-paper head-paper.nrrd CT-Bone
scene heart-paper heart-paper.nrrd CT-Cardiac
scene heart-coronary heart-paper.nrrd CT-Coronary-Arteries-3
[ "$have_real" = 1 ] && scene real-head real-head.nrrd CT-Bone

bench() {  # name out-subdir args...
  local name=$1 sub=$2
  shift 2
  echo "results: $sub" >&2
  "$bin/planecast-bench" --scene "$data/$name.json" --out "$out/$sub" --cache "$out/cache/$name" \
    --repeat "$repeat" --reference-divisor 8 "$@" > "$out/$sub.txt"
}
all="trilinear,plane,plane-paper,plane-crossings"
# Table 1: the paper's step on 1 thread (the paper's setting); the sweeps run on all cores
bench head-paper head-paper-1t --samplers trilinear,plane,plane-paper --steps 0.3 --threads 1 --truth head
bench heart-paper heart-paper-1t --samplers trilinear,plane,plane-paper --steps 0.3 --threads 1 --truth heart
# Sweeps: error against time on all cores
bench head-paper head-paper --samplers "$all" --steps 2,1,0.5,0.3 --threads 0 --truth head
bench heart-paper heart-paper --samplers "$all" --steps 2,1,0.5,0.3 --threads 0 \
  --classification post,pre --truth heart
bench heart-coronary heart-coronary --samplers trilinear,plane,plane-crossings --steps 2,1,0.5,0.3 \
  --plane-families most,fewest --threads 0 --truth heart
if [ "$have_real" = 1 ]; then
  bench real-head real-head --samplers "$all" --steps 2,1,0.5,0.3 --threads 0
fi
echo "load at end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/machine.txt"
echo "results: written under $out (*/results.md, */results.csv, */results.json, */plots)"
