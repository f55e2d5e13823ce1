# shellcheck shell=bash
# Sourced by the scripts that write render scenes (main-job.sh, results.sh, woodgrain-crops.sh):
# the one place their scene text is built (docs/scene.md).
#   oblique_scene FILE VOLUME TF SIZE [MEMBERS]
# writes to FILE a scene of VOLUME (a path, written as a JSON string) with the transfer function
# TF (a preset name, or an inline TF as a JSON object), SPEC §8's oblique view (anterior,
# azimuth 30, elevation 20), a SIZE × SIZE image, then MEMBERS: further JSON members
# (e.g. '"step": 0.3, "mode": "mip"').
oblique_scene() {
  local file=$1 volume=$2 tf=$3 size=$4 members=${5:-}
  [[ $tf == "{"* ]] || tf="\"$tf\""
  volume=$(python3 -c 'import json, sys; print(json.dumps(sys.argv[1]))' "$volume")
  cat > "$file" <<JSON
{
  "volume": $volume,
  "transfer_function": $tf,
  "camera": {"view": "anterior", "azimuth": 30, "elevation": 20},
  "image": {"width": $size, "height": $size}${members:+,
  $members}
}
JSON
}
