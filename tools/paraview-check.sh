#!/usr/bin/env bash
# The ParaView check, on an already-built tree (tools/build.sh first):
#   tools/paraview-check.sh
# installs ParaView and Xvfb if missing, then runs the `nightly` ParaView test
# (tests/paraview/: `octometric run` on cases/wj-medium, tools/paraview_metric.py under
# xvfb-run, the PNG checked not blank). Not part of tools/test.sh.
#
# Why a command of its own: on Debian 12 python3-paraview (pvpython's modules) conflicts
# with python3-vtk9, which libvtk9-dev depends on. Installing ParaView here therefore
# REMOVES libvtk9-dev and python3-vtk9 (the runtime libvtk9.1 stays, so the built binary
# still runs, but nothing that needs VTK's headers or CMake files can be configured or
# built until libvtk9-dev is back). tools/install-deps.sh, which tools/build.sh,
# tools/test.sh and tools/run-example.sh call first, sees libvtk9-dev missing
# (dpkg-query) and reinstalls it, which in turn removes python3-paraview again; after
# that this test skips (exit 77) until this command is run again.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${OCTOMETRIC_BUILD_DIR:-$root/build}"

if [ ! -f "$build/CTestTestfile.cmake" ] || [ ! -x "$build/apps/octometric/octometric" ]; then
  echo "paraview-check: no built tree in $build; run tools/build.sh first" \
       "(it needs libvtk9-dev, which installing ParaView removes)" >&2
  exit 2
fi

packages=(paraview python3-paraview xvfb xauth)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} > 0)); then
  echo "paraview-check: installing ${missing[*]} (removes libvtk9-dev and python3-vtk9;" \
       "tools/install-deps.sh puts them back)" >&2
  sudo=""
  if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq "${packages[@]}" >/dev/null
fi

# Fail, not skip, when ParaView still cannot run: this command exists to run the test.
OCTOMETRIC_REQUIRE_PARAVIEW=1 \
  ctest --test-dir "$build" -L nightly -R paraview --output-on-failure --no-tests=error
