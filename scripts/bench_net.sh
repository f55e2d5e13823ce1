#!/usr/bin/env bash
# Receive throughput of planecast-listen against DCMTK's storescp (--fork), same files, same
# sender: N storescu processes in parallel, one association each. Everything on 127.0.0.1.
# Usage: scripts/bench_net.sh BUILD_DIR [SERIES_DIR] [N] [REPEATS]
set -euo pipefail
build=${1:?build dir}
series=${2:-$(dirname "$0")/../../shared/dicom/ct_philips_head_tilt_minus18p5}
n=${3:-4}
repeats=${4:-3}
work=$(mktemp -d "${TMPDIR:-/tmp}/planecast-bench-net.XXXXXX")
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
for k in $(seq "$n"); do  # n copies with new SOP Instance UIDs: n x files distinct instances
  mkdir -p "$work/in/$k" && cp "$series"/* "$work/in/$k/"
  dcmodify -nb -gin "$work/in/$k"/* >/dev/null 2>&1
done
files=$(find "$work/in" -type f | wc -l)
port=$((20000 + RANDOM % 20000))
send() {  # one storescu per folder, all at once; prints seconds
  local t0 t1
  t0=$(date +%s.%N)
  for k in $(seq "$n"); do storescu -aet SENDER -aec BENCH 127.0.0.1 "$port" "$work/in/$k"/* & done
  wait $(jobs -p | grep -v "^$1\$")
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc
}
wait_port() { for _ in $(seq 100); do echoscu -aec BENCH 127.0.0.1 "$port" 2>/dev/null && return; sleep 0.1; done; }
for run in $(seq "$repeats"); do
  rm -rf "$work/out" && mkdir -p "$work/out"
  storescp --fork -aet BENCH -od "$work/out" "$port" & pid=$!
  wait_port; s=$(send $pid); kill $pid; wait $pid 2>/dev/null || true
  echo "storescp          run $run: $files instances in $s s: $(echo "$files / $s" | bc -l | cut -c1-6) inst/s"
  rm -rf "$work/out" && mkdir -p "$work/out"
  "$build/bin/planecast-listen" --aet BENCH --port "$port" --out "$work/out" 2>/dev/null & pid=$!
  wait_port; s=$(send $pid); kill $pid; wait $pid 2>/dev/null || true
  echo "planecast-listen  run $run: $files instances in $s s: $(echo "$files / $s" | bc -l | cut -c1-6) inst/s"
done
