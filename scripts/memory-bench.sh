#!/usr/bin/env bash
# Peak resident memory of the apps on a large head phantom (issue 13, point 9; docs/memory.md).
# Usage: scripts/memory-bench.sh [BUILD_DIR] [--extent X,Y,Z] [--keep]
#   Makes a head phantom (default 512 x 512 x 1200 int16, 629 MB of voxels) as a DICOM folder,
#   exports it as NRRD, NIfTI (.nii, .nii.gz) and MetaImage (.mha) with planecast-import, and
#   measures the peak RSS (/usr/bin/time -v, "Maximum resident set size") of import, render and
#   window (each input), resample NIfTI -> NIfTI and report (DICOM folder), one at a time.
#   Prints a Markdown table: app, input, peak RSS MB, volume MB, ratio, bound, pass/fail.
#   Bounds: 1.2 x volume + 64 MB; resample: input + output + 64 MB; report: the acquired stack +
#   its resampled grid + 64 MB. MB = 10^6 bytes. Everything generated lives in
#   BUILD_DIR/memory-bench/ and is removed at the end unless --keep. Exit 1 if a row fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build"
extent="512,512,1200"
keep=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --extent) extent="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n 2,11p "$0"; exit 0 ;;
    *) build="$1"; shift ;;
  esac
done
bin="$build/bin"
for app in phantom import render window resample report; do
  [[ -x "$bin/planecast-$app" ]] || { echo "memory-bench: $bin/planecast-$app missing (build it)" >&2; exit 2; }
done
[[ -x /usr/bin/time ]] || { echo "memory-bench: /usr/bin/time missing (apt-get install time)" >&2; exit 2; }
IFS=, read -r ex ey ez <<<"$extent"
work="$build/memory-bench"
if [[ -e "$work" ]]; then
  echo "memory-bench: $work exists (left by an earlier --keep run?); remove it first" >&2
  exit 2
fi
mkdir -p "$work"
cleanup() { [[ $keep == 1 ]] || rm -rf -- "$work"; }
trap cleanup EXIT

# The phantom: the head-paper scene's anatomy and spacing, at the requested extent
cat >"$work/head.json" <<EOF
{
  "description": "memory benchmark head phantom: $ex x $ey x $ez int16",
  "phantom": "head",
  "geometry": { "extent": [$ex, $ey, $ez], "spacing": [0.486, 0.486, $(python3 -c "print(round(206.5 / $ez, 6))")] },
  "storage": { "rescale_intercept": -1024 }
}
EOF
echo "memory-bench: phantom $ex x $ey x $ez -> $work/dicom" >&2
"$bin/planecast-phantom" --scene "$work/head.json" --out "$work/dicom" >/dev/null

rows="$work/rows.tsv"
: >"$rows"
# measure APP INPUT BOUND_MB VOLUME_MB -- COMMAND...: runs COMMAND under /usr/bin/time -v
measure() {
  local app="$1" input="$2" bound="$3" vol="$4"
  shift 5
  local tag="${app}-${input//[^A-Za-z0-9.]/_}"
  tag=${tag:0:80}
  echo "memory-bench: $app $input" >&2
  if ! /usr/bin/time -v -o "$work/time-$tag.txt" "$@" >"$work/out-$tag.txt" 2>"$work/log-$tag.txt"; then
    echo "memory-bench: $app $input failed:" >&2
    tail -5 "$work/log-$tag.txt" >&2
    printf '%s\t%s\t%s\t%s\t%s\n' "$app" "$input" "-1" "$vol" "$bound" >>"$rows"
    return
  fi
  # resample: input + output + 64 MB, the output grid from the run's --json
  [[ $bound == resample ]] && bound=$(python3 -c "
import json, sys
j = json.load(open(sys.argv[1]))
e = j['output']['extent']
print(f'{$vol + e[0] * e[1] * e[2] * (4 if j[\"float_output_promoted\"] else 2) / 1e6 + 64:.1f}')" \
    "$work/out-$tag.txt")
  local kb
  kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$work/time-$tag.txt")
  printf '%s\t%s\t%s\t%s\t%s\n' "$app" "$input" "$kb" "$vol" "$bound" >>"$rows"
  echo "memory-bench:   $((kb / 1024)) MiB, $(awk -F': ' '/Elapsed/ {print $2}' "$work/time-$tag.txt")" >&2
}
mb() { python3 -c "print(f'{$1:.1f}')"; }
vol_mb=$(mb "$ex * $ey * $ez * 2 / 1e6")
bound1=$(mb "1.2 * $vol_mb + 64")

# Import: DICOM folder -> each format (these files are the inputs below)
for f in nrrd nii nii.gz mha; do
  measure import "dicom -> .$f" "$bound1" "$vol_mb" -- \
    "$bin/planecast-import" "$work/dicom" --out "$work/head.$f"
done
# Render: one scene per input (a folder is imported and resampled on the fly)
for src in dicom head.nrrd head.nii head.nii.gz head.mha; do
  scene="$work/render-${src//./_}.json"
  printf '{"volume": "%s", "transfer_function": "CT-Bone", "image": {"width": 256, "height": 256}}\n' \
    "$src" >"$scene"
  measure render "$src" "$bound1" "$vol_mb" -- \
    "$bin/planecast-render" --scene "$scene" --out "$work/render-${src//./_}.png"
done
# Window: one axial plane of each input
for src in dicom head.nrrd head.nii head.nii.gz head.mha; do
  measure window "$src" "$bound1" "$vol_mb" -- \
    "$bin/planecast-window" "$work/$src" --preset brain --out "$work/window-${src//./_}.png"
done
# Resample NIfTI -> NIfTI: the default grid (identity) and a coarser 1 mm grid (a real
# resample); the bound adds the output grid's bytes, taken from the run's own --json
for spacing in keep 1,1,1; do
  tag=${spacing//,/_}
  measure resample "head.nii -> .nii (--spacing $spacing)" "resample" "$vol_mb" -- \
    "$bin/planecast-resample" "$work/head.nii" --out "$work/resampled-$tag.nii" \
    --spacing "$spacing" --json
  rm -f "$work/resampled-$tag.nii"
done
# Report of the DICOM folder (HTML; bench sweep included): acquired stack + its LPS grid
measure report dicom "$(mb "2 * $vol_mb + 64")" "$vol_mb" -- \
  "$bin/planecast-report" "$work/dicom" --out "$work/report"

python3 - "$rows" <<'EOF'
import sys
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1]) if l.strip()]
print("| app | input | peak RSS MB | volume MB | ratio | bound MB | result |")
print("|---|---|---:|---:|---:|---:|---|")
bad = 0
for app, inp, kb, vol, bound in rows:
    kb, vol, bound = float(kb), float(vol), float(bound)
    if kb < 0:
        print(f"| {app} | {inp} | failed | {vol:.1f} | | {bound:.1f} | FAIL |")
        bad += 1
        continue
    peak = kb * 1024 / 1e6
    ok = peak <= bound
    bad += not ok
    print(f"| {app} | {inp} | {peak:.1f} | {vol:.1f} | {peak / vol:.2f} | {bound:.1f} | "
          f"{'pass' if ok else 'FAIL'} |")
sys.exit(1 if bad else 0)
EOF
