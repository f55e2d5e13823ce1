#!/usr/bin/env bash
# Regenerates docs/results.md entirely, with every table and plot behind it: the paper's head and
# heart workloads (planecast-phantom -> planecast-import), one real CT series from ../shared/dicom
# (planecast-import -> planecast-resample), then planecast-bench on each scene in composite and
# MIP, over samplers x plane strides x steps (incl. the plane sampler's knot-exact mode) x
# classifications (post, pre where it is swept, and pre-integrated when the renderer has it).
# The tables and the text skeleton of docs/results.md are generated (scripts/results_doc.py);
# the hand-written reading of each section comes from docs/results.notes.md.
#
#   scripts/results.sh [BUILD_DIR] [OUT_DIR]
#   REPEAT=3 IMAGE=512 DOC=docs/results.md scripts/results.sh    (the defaults)
#
# Runtime (OUT_DIR/machine.txt records it): measured 18 minutes at IMAGE=128 REPEAT=1 on 2 cores
# under load 12 (fixed costs dominate there: the head's 2x-refined analytic truth, 616 M int16
# voxels, is sampled twice (composite, MIP) and the heart's three times); at IMAGE=512 REPEAT=3
# expect about an hour on 2 quiet cores (an estimate: the renders scale with the pixels).
# Rerunning reuses OUT_DIR/cache (a different build recomputes everything).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
out=${2:-"$build/results"}
bin="$build/bin"
repeat=${REPEAT:-3}
image=${IMAGE:-512}
doc=${DOC:-"$root/docs/results.md"}
shared=${PLANECAST_SHARED_DIR:-"$root/../shared"}
started=$(date +%s)

cmake --build "$build" --target planecast-phantom planecast-import planecast-resample \
  planecast-bench -- -j2 -l 3
mkdir -p "$out/data"
data="$out/data"
# Timings depend on what else runs: record the machine and its load next to the results
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores"
  echo "load at start: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "settings: REPEAT=$repeat IMAGE=$image"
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

# Render scenes: oblique view (azimuth 30, elevation 20), IMAGE², bone TF for heads, cardiac TF
# for the heart (SPEC §8); the MIP scenes use CT-MIP
# shellcheck source=scene.sh
source "$root/scripts/scene.sh"
scene() {  # name volume tf mode
  oblique_scene "$data/$1.json" "$2" "$3" "$image" "\"mode\": \"$4\""
}
scene head-paper head-paper.nrrd CT-Bone composite
scene head-paper-mip head-paper.nrrd CT-MIP mip
scene heart-paper heart-paper.nrrd CT-Cardiac composite
scene heart-paper-mip heart-paper.nrrd CT-MIP mip
scene heart-coronary heart-paper.nrrd CT-Coronary-Arteries-3 composite
[ "$have_real" = 1 ] && scene real-head real-head.nrrd CT-Bone composite

# Pre-integrated classification when this build's renderer has it: planecast-bench refuses an
# unknown classification with exit 2 before touching the (here missing) scene, which is exit 3
probe="$out/.probe"
rc=0
"$bin/planecast-bench" --scene "$probe/none.json" --out "$probe" --classification preintegrated \
  >/dev/null 2>&1 || rc=$?
rm -rf "$probe"
pi=""
[ "$rc" = 3 ] && pi=",preintegrated"
echo "classifications: post${pi} (pre on the heart)" >> "$out/machine.txt"

bench() {  # name out-subdir args...
  local name=$1 sub=$2
  shift 2
  echo "results: $sub" >&2
  "$bin/planecast-bench" --scene "$data/$name.json" --out "$out/$sub" --cache "$out/cache/$name" \
    --repeat "$repeat" --reference-divisor 8 "$@" > "$out/$sub.txt"
}
# Table 1: the paper's step on 1 thread (the paper's setting); the sweeps run on all cores
bench head-paper head-paper-1t --samplers trilinear,plane,plane-paper --steps 0.3 --threads 1
bench heart-paper heart-paper-1t --samplers trilinear,plane,plane-paper --steps 0.3 --threads 1
# Sweeps: error against time on all cores; knots = the plane sampler's knot-exact mode, where the
# renderer has it for the mode (a refused configuration is listed as skipped)
sweep="--samplers trilinear,plane,plane-crossings --threads 0"
bench head-paper-mip head-paper-mip $sweep --steps 1,0.5,0.3,0.15,0.075,knots \
  --plane-strides 1,2,4,8 --truth head-ct
bench heart-paper-mip heart-paper-mip $sweep --steps 1,0.5,0.3,0.15,0.075,knots \
  --plane-strides 1,2,4,8 --truth chest-cta
bench head-paper head-paper $sweep --steps 2,1,0.5,0.3,0.15,knots --plane-strides 1,2,4 \
  --classification "post$pi" --truth head-ct
bench heart-paper heart-paper $sweep --steps 2,1,0.5,0.3,0.15,knots --plane-strides 1,2,4 \
  --classification "post,pre$pi" --truth chest-cta
bench heart-coronary heart-coronary $sweep --steps 2,1,0.5,0.3,knots --plane-strides 1,2 \
  --classification "post$pi" --truth chest-cta
if [ "$have_real" = 1 ]; then
  bench real-head real-head --samplers trilinear,plane,plane-paper,plane-crossings --threads 0 \
    --steps 2,1,0.5,0.3,knots --plane-strides 1,2 --classification "post$pi"
fi
echo "load at end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$out/machine.txt"
echo "runtime: $(( $(date +%s) - started )) s" >> "$out/machine.txt"
python3 "$root/scripts/results_doc.py" "$out" "$root/docs/results.notes.md" > "$doc.tmp"
mv "$doc.tmp" "$doc"
echo "results: written under $out (*/results.md, */results.csv, */results.json, */plots); $doc"
