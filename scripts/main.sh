#!/usr/bin/env bash
# README command one: install what is missing, build, and run the main job on the bundled
# synthetic data. Idempotent; outputs go under build/main/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/bootstrap.sh"
"$root/scripts/build.sh" "$root/build"
exec "$root/scripts/main-job.sh" "$root/build"
