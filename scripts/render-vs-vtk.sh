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
# planecast dependencies, so scripts/bootstrap.sh does not install them. Prints one Markdown table:
# VTK's median frame time, planecast's median (trilinear and plane samplers; composite with
# empty-space skipping + early termination at 0.99 like VTK's space leaping, MIP with skipping by
# the macro cells' max like VTK's MIP space leaping), and the plane/VTK time ratio. The planecast
# numbers come from one planecast-bench run per workload and thread count: trilinear and plane at
# VTK's 0.3 mm, and the plane sampler's best configuration (knots and strides for MIP; steps,
# strides, knots and pre-integrated segments where the renderer has them for composite): the
# fastest whose RMSE against the SPEC §7 reference (trilinear, post, 0.3/16 mm) is at most
# trilinear's at 0.3 mm ("equal or lower error"; scripts/vtk_row.py). Its time over VTK's is
# printed against issue 12's targets (<= 0.15x head MIP, <= 0.25x head bone and heart soft, 2
# threads). Nothing is written outside WORKDIR.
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
[ -x "$root/build/bin/planecast-bench" ] || "$root/scripts/build.sh" "$root/build" >&2

xvfb_pid=""
# planecast-bench's cache lives for this run only: every time in the table is from this session
cache="$work/out/cache-run-$$"
trap '[ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null; rm -rf "$cache" "$work/out/probe"' EXIT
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
  # MIP: skipping by the macro cells' max (exact), as VTK's MIP helper leaps with its min/max volume
  if [ "$preset" = mip ]; then mode=mip effects='"effects": {"empty_space_skipping": true}'; fi
  cat >"$work/out/$vol-$preset.json" <<EOF
{"volume": "$work/data/$vol.mhd", "transfer_function": $tf,
 "camera": {"view": "anterior", "azimuth": 30, "elevation": 20, "projection": "perspective"},
 "image": {"width": 512, "height": 512}, "step": 0.3, "mode": "$mode", $effects}
EOF
  echo "$work/out/$vol-$preset.json"
}

json_field() { python3 -c "import json,sys; print(json.loads(sys.stdin.readline())['$1'])"; }

# Pre-integrated classification when this build has it (planecast-bench: unknown = exit 2, before
# it reads the missing scene = exit 3)
rc=0
"$root/build/bin/planecast-bench" --scene "$work/out/none.json" --out "$work/out/probe" \
  --classification preintegrated >/dev/null 2>&1 || rc=$?
pi=""
[ "$rc" = 3 ] && pi=",preintegrated"

echo "| workload | threads | VTK FixedPoint s | planecast trilinear 0.3 mm s (RMSE) | planecast plane 0.3 mm s (RMSE) | plane best config | its s (RMSE) | plane best / VTK | target | met | trilinear / plane best |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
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
    # planecast: trilinear at VTK's 0.3 mm and the plane sampler's configurations (steps,
    # strides, knots; pre-integrated when built in), each against the SPEC §7 reference
    # (trilinear, post, 0.3 / 16 mm), in one planecast-bench run
    if [ "$preset" = mip ]; then
      args=(--steps 0.3,knots --plane-strides 1,2,4,8 --classification post)
    else
      args=(--steps 0.6,0.3,knots --plane-strides 1,2,4 --classification "post$pi")
    fi
    res="$work/out/bench-$vol-$preset-t$threads"
    "$root/build/bin/planecast-bench" --scene "$sc" --out "$res" --cache "$cache" \
      --samplers trilinear,plane,plane-crossings --threads "$threads" --repeat "$frames" \
      --reference-divisor 16 --no-plots "${args[@]}" >"$res.log" 2>&1
    python3 "$root/scripts/vtk_row.py" "$vol $preset" "$threads" "$vtk" "$res/results.json"
  done
done
