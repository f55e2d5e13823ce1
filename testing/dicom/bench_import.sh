#!/usr/bin/env bash
# Import benchmark (docs/dicom.md): planecast-import vs dcm2niix on the same DICOM folder, both
# writing uncompressed NIfTI to the same disk; median of N runs of wall time and peak RSS
# (/usr/bin/time -v). Usage: bench_import.sh BUILD_DIR DICOM_DIR [RUNS=5]
set -euo pipefail
build=$1 dir=$2 runs=${3:-5}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

measure() {  # name, command...: prints "name median_s median_MB"
    local name=$1; shift
    local times=() rss=()
    for ((i = 0; i < runs; i++)); do
        rm -rf "$out"/*
        if ! /usr/bin/time -v "$@" >"$out/log" 2>&1; then
            echo "$name failed: $(grep -v '^\s' "$out/log" | head -2 | tr '\n' ' ')"
            return
        fi
        times+=("$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, a, ":"); s = 0;
                   for (i = 1; i <= n; i++) s = s * 60 + a[i]; print s}' "$out/log")")
        rss+=("$(awk -F': ' '/Maximum resident set size/ {print $2 / 1024}' "$out/log")")
    done
    local mt mr
    mt=$(printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}')
    mr=$(printf '%s\n' "${rss[@]}" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}')
    printf '%-12s wall %6.2f s   peak RSS %7.1f MB   (runs: %s)\n' "$name" "$mt" "$mr" "${times[*]}"
}

echo "folder: $dir ($(ls "$dir" | wc -l) files, $(du -sh "$dir" | cut -f1))"
measure planecast "$build/bin/planecast-import" "$dir" --out "$out/pc.nii"
measure dcm2niix dcm2niix -z n -b n -f d2n -o "$out" "$dir"
