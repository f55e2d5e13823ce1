#!/usr/bin/env bash
# planecast-render side by side with the VTK peer (../shared/peers/vtk-cpu: VTK 9.1's
# vtkFixedPointVolumeRayCastMapper) on the paper's workloads, in one session, on the very same
# volumes, transfer functions (the peer's bone / soft / mip, inline in planecast's scenes), 512²
# image, perspective 30°, anterior view at azimuth 30° / elevation 20°, step 0.3 mm.
#
#   bash scripts/render-vs-vtk.sh [WORKDIR]       (default /tmp/planecast-vs-vtk)
#   THREADS="2 1" FRAMES=5 bash scripts/render-vs-vtk.sh
#
# Needs Debian's libvtk9-dev and xvfb (VTK 9.1 needs an X display even off screen); they are not
# planecast dependencies, so scripts/bootstrap.sh does not install them. Prints one Markdown
# table: VTK's median frame time, planecast's median (trilinear and plane samplers; composite
# with empty-space skipping + early termination at 0.99 like VTK's space leaping, MIP brute
# force), and the plane/VTK time ratio. Nothing is written outside WORKDIR.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
peer=$(cd "$root/../shared/peers/vtk-cpu" && pwd)
work=${1:-/tmp/planecast-vs-vtk}
threads_list=${THREADS:-"2 1"}
frames=${FRAMES:-5}
mkdir -p "$work/data" "$work/out"

for pkg in libvtk9-dev xvfb; do
  dpkg -s "$pkg" >/dev/null 2>&1 || {
    echo "render-vs-vtk: $pkg is not installed (apt-get install libvtk9-dev xvfb)" >&2
    exit 3
  }
done
cmake -S "$peer" -B "$work/peer-build" -DCMAKE_BUILD_TYPE=Release >"$work/out/peer-cmake.log"
cmake --build "$work/peer-build" -j"$(nproc)" >"$work/out/peer-build.log"
for v in head heart; do
  [ -f "$work/data/$v.raw" ] || "$work/peer-build/gen_volume" "$v" "$work/data" >&2
done
[ -x "$root/build/bin/planecast-render" ] || "$root/scripts/build.sh" "$root/build" >&2

xvfb_pid=""
trap '[ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null || true' EXIT
display=:$((90 + RANDOM % 100))
Xvfb "$display" -screen 0 1280x1024x24 -nolisten tcp >"$work/out/xvfb.log" 2>&1 &
xvfb_pid=$!
sleep 2

# The peer's presets (src/common.h), as planecast inline transfer functions (opacity per mm)
tf_bone='{"name": "peer-bone", "scalar_opacity": [[-1024, 0], [150, 0], [1500, 1], [3071, 1]],
  "color": [[-1024, 0, 0, 0], [150, 0.93, 0.84, 0.70], [600, 0.97, 0.93, 0.85], [1500, 1, 1, 1]]}'
tf_soft='{"name": "peer-soft", "scalar_opacity": [[-1024, 0], [-150, 0], [20, 0.02], [60, 0.04],
  [150, 0.10], [300, 0.35], [1000, 0.80], [3071, 0.80]],
  "color": [[-1024, 0, 0, 0], [-150, 0.55, 0.25, 0.15], [20, 0.85, 0.55, 0.45],
  [60, 0.90, 0.60, 0.50], [300, 0.90, 0.25, 0.20], [1000, 1.0, 1.0, 0.95]]}'
tf_mip='{"name": "peer-mip", "scalar_opacity": [[-1024, 1], [3071, 1]],
  "color": [[-1024, 0, 0, 0], [-200, 0, 0, 0], [1300, 1, 1, 1]]}'

scene() {  # volume preset -> scene file
  local vol=$1 preset=$2 tf mode effects
  case $preset in
    bone) tf=$tf_bone ;;
    soft) tf=$tf_soft ;;
    mip) tf=$tf_mip ;;
  esac
  mode=composite
  effects='"effects": {"empty_space_skipping": true, "early_termination": 0.99}'
  if [ "$preset" = mip ]; then mode=mip effects='"effects": {}'; fi
  cat >"$work/out/$vol-$preset.json" <<EOF
{"volume": "$work/data/$vol.mhd", "transfer_function": $tf,
 "camera": {"view": "anterior", "azimuth": 30, "elevation": 20, "projection": "perspective"},
 "image": {"width": 512, "height": 512}, "step": 0.3, "mode": "$mode", $effects}
EOF
  echo "$work/out/$vol-$preset.json"
}

json_field() { python3 -c "import json,sys; print(json.loads(sys.stdin.readline())['$1'])"; }

echo "| workload | threads | VTK FixedPoint s | planecast trilinear s | planecast plane s | plane / VTK | trilinear / plane |"
echo "|---|---|---|---|---|---|---|"
for threads in $threads_list; do
  for wl in head:bone head:mip heart:soft heart:mip; do
    vol=${wl%%:*} preset=${wl##*:}
    rm -f "$work/out/vtk.jsonl"
    DISPLAY=$display "$work/peer-build/bench_vtk" --volume "$work/data/$vol.mhd" \
      --mapper fixedpoint --preset "$preset" --proj persp --frames "$frames" \
      --label "$vol-$preset-t$threads" --json "$work/out/vtk.jsonl" --threads "$threads" \
      >"$work/out/vtk-$vol-$preset-t$threads.log" 2>&1
    vtk=$(head -n 1 "$work/out/vtk.jsonl" | json_field median_s)
    sc=$(scene "$vol" "$preset")
    t_tri=$("$root/build/bin/planecast-render" --scene "$sc" --out "$work/out/$vol-$preset-tri.png" \
      --sampler trilinear --threads "$threads" --repeat "$frames" --json | json_field seconds)
    t_pl=$("$root/build/bin/planecast-render" --scene "$sc" --out "$work/out/$vol-$preset-plane.png" \
      --sampler plane --threads "$threads" --repeat "$frames" --json | json_field seconds)
    python3 - "$vol $preset" "$threads" "$vtk" "$t_tri" "$t_pl" <<'EOF'
import sys
wl, th, vtk, tri, pl = sys.argv[1], sys.argv[2], *map(float, sys.argv[3:])
print(f"| {wl} | {th} | {vtk:.3f} | {tri:.3f} | {pl:.3f} | {pl / vtk:.2f} | {tri / pl:.2f} |")
EOF
  done
done
