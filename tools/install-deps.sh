#!/usr/bin/env bash
# Installs the Debian packages octometric builds and tests with, if any is missing.
set -euo pipefail
packages=(cmake ninja-build g++ pkg-config python3
          libeigen3-dev libvtk9-dev libtet1.5-dev libboost-program-options-dev
          catch2 nlohmann-json3-dev gmsh)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
# tools/paraview-check.sh installs python3-paraview, which conflicts with python3-vtk9
# (a dependency of libvtk9-dev), so that removed libvtk9-dev. apt will not undo that on
# its own ("pkgProblemResolver::Resolve generated breaks"): ask it to remove
# python3-paraview in the same transaction (`pkg-`), and the ParaView test skips again.
removals=()
if [[ " ${missing[*]} " == *" libvtk9-dev "* ]] &&
   dpkg-query -W -f='${Status}' python3-paraview 2>/dev/null | grep -q "install ok installed"; then
  removals+=(python3-paraview-)
fi
echo "install-deps: installing ${missing[*]}${removals[*]:+ (removing python3-paraview)}" >&2
sudo=""
if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" "${removals[@]}" >/dev/null
