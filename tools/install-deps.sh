#!/usr/bin/env bash
# Installs the Debian packages octometric builds and tests with, if any is missing.
set -euo pipefail
packages=(cmake ninja-build g++ pkg-config python3
          libeigen3-dev libvtk9-dev libtet1.5-dev libboost-program-options-dev
          catch2 nlohmann-json3-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
