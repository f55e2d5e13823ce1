#!/usr/bin/env bash
# The main job on the bundled synthetic data, given a built tree (README command one):
#   phantom → scan → import → resample → window → render (both samplers) → bench → report
# Every phantom study in data-synthetic/scenes/ is generated; the chain then runs on the
# head and heart phantoms. Outputs go under BUILD_DIR/main/; the last lines say where.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
out="$build/main"
bin="$build/bin"
start=$SECONDS
mkdir -p "$out"

step() { echo "main: $*" >&2; }
# shellcheck source=scene.sh
source "$root/scripts/scene.sh"

# 1. Phantom studies (DICOM) for every shipped scene
mkdir -p "$out/phantoms"
count=0
for scene in "$root"/data-synthetic/scenes/*.json; do
  name=$(basename "$scene" .json)
  "$bin/planecast-phantom" --scene "$scene" --out "$out/phantoms/$name" --force >/dev/null
  count=$((count + 1))
done
step "$count phantom studies written under $out/phantoms ($((SECONDS - start)) s)"

# 2. The chain on the head and heart phantoms. The small variants keep the sweep short; the
#    paper-size studies (head-paper, heart-paper) are rendered once with each sampler.
chain() {
  local study=$1 preset=$2 tf=$3 truth=$4 steps=$5 size=$6
  local dir="$out/$study"
  mkdir -p "$dir"
  "$bin/planecast-scan" "$out/phantoms/$study" > "$dir/scan.txt"
  "$bin/planecast-scan" --json "$out/phantoms/$study" > "$dir/scan.json"
  "$bin/planecast-import" "$out/phantoms/$study" --series 0 --out "$dir/stack.nrrd" \
    --sidecar "$dir/stack.json"
  "$bin/planecast-resample" "$dir/stack.nrrd" --out "$dir/volume.nrrd" --interp linear \
    --sidecar "$dir/resample.json"
  for view in axial coronal sagittal; do
    "$bin/planecast-window" "$dir/volume.nrrd" --preset "$preset" --view "$view" --montage 9 \
      --out "$dir/window-$preset-$view.png"
  done
  oblique_scene "$dir/scene.json" volume.nrrd "$tf" "$size" \
    '"step": 0.3, "classification": "preintegrated"'
  for sampler in trilinear plane; do
    "$bin/planecast-render" --scene "$dir/scene.json" --sampler "$sampler" \
      --out "$dir/render-$sampler.png" --json > "$dir/render-$sampler.json"
  done
  if [ -n "$steps" ]; then
    "$bin/planecast-bench" --scene "$dir/scene.json" --out "$dir/bench" --truth "$truth" \
      --samplers trilinear,plane,plane-crossings --steps "$steps" --threads 0 --repeat 3 \
      --reference-divisor 8 > "$dir/bench.txt"
  fi
  step "$study: scan, import, resample, window, render, bench done ($((SECONDS - start)) s)"
}

chain head-small brain CT-Bone head-ct 1,0.5,0.3,0.15 256
chain heart-small cardiac CT-Coronary-Arteries-3 chest-cta 1,0.5,0.3,0.15 256
chain head-paper brain CT-Bone head-ct "" 512
chain heart-paper cardiac CT-Coronary-Arteries-3 chest-cta "" 512

# 3. Research reports (HTML, self-contained) for the small studies
for study in head-small heart-small; do
  "$bin/planecast-report" "$out/phantoms/$study" --out "$out/$study/report" >/dev/null
done

echo "main: done in $((SECONDS - start)) s. Results:"
for study in head-small heart-small head-paper heart-paper; do
  echo "  $out/$study/  (scan.txt, volume.nrrd, window-*.png, render-*.png$(
    [ -d "$out/$study/bench" ] && echo ", bench/results.csv, bench/*.png")$(
    [ -d "$out/$study/report" ] && echo ", report/report.html"))"
done
