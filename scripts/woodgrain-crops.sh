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
  cat > "$dir/scene.json" <<JSON
{
  "volume": "volume.nrrd",
  "transfer_function": "$tf",
  "camera": {"view": "anterior", "azimuth": 30, "elevation": 20},
  "image": {"width": 512, "height": 512},
  "step": 0.3
}
JSON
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
echo "woodgrain: renders under $out"
