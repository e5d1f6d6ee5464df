#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on a shipped case:
#   tools/run-example.sh [CASE]      (default: wj-medium; output in out/CASE/)
# The command (surface, octree, ...) is the one the case's expected.json names.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
case_name="${1:-wj-medium}"
case_dir="$root/cases/$case_name"
if [ ! -f "$case_dir/expected.json" ]; then
  echo "run-example: no case '$case_name' in $root/cases" >&2
  exit 2
fi
"$root/tools/build.sh"
command=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["command"])' \
  "$case_dir/expected.json")
"$root/build/apps/octometric/octometric" "$command" "$case_dir/input.stl" \
  --config "$case_dir/case.ini" --out "$root/out/$case_name"
echo "wrote $(ls "$root/out/$case_name" | tr '\n' ' ')in $root/out/$case_name; summary:"
cat "$root/out/$case_name/summary.json"
