#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on a shipped case:
#   tools/run-example.sh [CASE]      (default: torus; output in out/CASE/)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
case_name="${1:-torus}"
"$root/tools/build.sh"
case_dir="$root/cases/$case_name"
"$root/build/apps/octometric/octometric" surface "$case_dir/input.stl" \
  --config "$case_dir/case.ini" --out "$root/out/$case_name"
echo "wrote $root/out/$case_name/surface.vtp and summary.json:"
cat "$root/out/$case_name/summary.json"
