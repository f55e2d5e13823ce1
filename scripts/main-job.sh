#!/usr/bin/env bash
# The main job on the bundled synthetic data, given a built tree: generates every phantom study
# in data-synthetic/scenes/ under BUILD_DIR/main/phantoms and prints what was written.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
out="$build/main"
bin="$build/bin"
mkdir -p "$out/phantoms"
count=0
start=$SECONDS
for scene in "$root"/data-synthetic/scenes/*.json; do
  name=$(basename "$scene" .json)
  "$bin/planecast-phantom" --scene "$scene" --out "$out/phantoms/$name" --force
  count=$((count + 1))
done
echo "main: $count phantom studies written under $out/phantoms in $((SECONDS - start)) s"
