#!/usr/bin/env bash
# Wood-grain rings before/after pre-integrated classification (issue 12, docs/render.md): the
# main job's heart-paper and head-paper chain (phantom → import → resample), rendered at the
# main job's default settings (0.3 mm, CT-Cardiac / CT-Bone, 512², both samplers) with post
# and preintegrated classification, plus a trilinear post reference at 0.0375 mm; crops of the
# renders and each image's error against the reference. Outputs under BUILD_DIR/woodgrain/.
#   bash scripts/woodgrain-crops.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
bin="$build/bin"
out="$build/woodgrain"
mkdir -p "$out"
# shellcheck source=scene.sh
source "$root/scripts/scene.sh"
volume() {  # study → $out/$study/volume.nrrd (once)
  local study=$1 dir="$out/$1"
  mkdir -p "$dir"
  [ -f "$dir/volume.nrrd" ] && return
  "$bin/planecast-phantom" --scene "$root/data-synthetic/scenes/$study.json" --out "$dir/dicom" \
    --force >/dev/null
  "$bin/planecast-import" "$dir/dicom" --series 0 --out "$dir/stack.nrrd" >/dev/null
  "$bin/planecast-resample" "$dir/stack.nrrd" --out "$dir/volume.nrrd" --interp linear >/dev/null
}
for spec in "heart-paper CT-Cardiac" "head-paper CT-Bone"; do
  set -- $spec
  study=$1 tf=$2 dir="$out/$1"
  volume "$study"
  oblique_scene "$dir/scene.json" volume.nrrd "$tf" 512 '"step": 0.3'
  "$bin/planecast-render" --scene "$dir/scene.json" --step 0.0375 --out "$dir/reference.exr" \
    --json > "$dir/reference.json"
  for sampler in trilinear plane; do
    for cls in post preintegrated; do
      "$bin/planecast-render" --scene "$dir/scene.json" --sampler "$sampler" \
        --classification "$cls" --repeat 3 --out "$dir/$sampler-$cls.png" --json \
        > "$dir/$sampler-$cls.json"
      "$bin/planecast-render" --scene "$dir/scene.json" --sampler "$sampler" \
        --classification "$cls" --out "$dir/$sampler-$cls.exr" >/dev/null
    done
  done
  "$bin/planecast-render" --scene "$dir/scene.json" --sampler plane --step knots \
    --classification preintegrated --repeat 3 --out "$dir/knots-preintegrated.png" --json \
    > "$dir/knots-preintegrated.json"
  "$bin/planecast-render" --scene "$dir/scene.json" --sampler plane --step knots \
    --classification preintegrated --out "$dir/knots-preintegrated.exr" >/dev/null
done
# Errors against the reference and 2x crops (docs/images/woodgrain-*.png are copies of these)
g++ -O2 -std=c++20 -o "$out/woodgrain-tool" "$root/scripts/woodgrain-tool.cpp" \
  -I"$root/libs/imageio/include" -I"$root/libs/metrics/include" -I"$root/libs/core/include" \
  "$build/libs/metrics/libplanecast_metrics.a" "$build/libs/imageio/libplanecast_imageio.a" \
  "$build/libs/core/libplanecast_core.a" -lOpenImageIO -lOpenImageIO_Util
: > "$out/errors.txt"
for spec in "heart-paper 280 110" "head-paper 180 300"; do
  set -- $spec
  study=$1 dir="$out/$1"
  for r in trilinear-post trilinear-preintegrated plane-post plane-preintegrated \
    knots-preintegrated; do
    echo "$study $r: $("$out/woodgrain-tool" "$dir/reference.exr" "$dir/$r.exr" "$dir/$r.png" \
      "$out/woodgrain-${study%-paper}-$r.png" "$2" "$3" 128 128)" >> "$out/errors.txt"
  done
done
cat "$out/errors.txt"
echo "woodgrain: renders, crops and errors.txt under $out"
