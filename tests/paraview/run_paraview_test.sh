#!/usr/bin/env bash
# The `nightly` ParaView check (tests/paraview/CMakeLists.txt):
#   run_paraview_test.sh OCTOMETRIC SOURCE_DIR CASE
# runs `octometric run` on cases/CASE into a temporary directory, draws DIR/metric.vtu
# with `xvfb-run -a pvpython tools/paraview_metric.py`, and checks the PNG is a picture
# (tests/paraview/check_png.py). Exit 77 (CTest: skipped) when ParaView's Python cannot
# run here: no pvpython, pvpython without its paraview module (python3-paraview, which
# tools/install-deps.sh removes when it reinstalls libvtk9-dev), or neither xvfb-run nor
# a display. With OCTOMETRIC_REQUIRE_PARAVIEW=1 (tools/paraview-check.sh) those fail
# instead. The directory is removed on success and kept (and named) on failure.
set -uo pipefail
octometric="$1"
source_dir="$2"
case_name="$3"
case_dir="$source_dir/cases/$case_name"

unavailable() {
  echo "paraview test: $*" >&2
  if [ "${OCTOMETRIC_REQUIRE_PARAVIEW:-0}" = 1 ]; then
    exit 1
  fi
  echo "paraview test: skipped" >&2
  exit 77
}

pvpython="$(command -v pvpython || true)"
[ -n "$pvpython" ] || unavailable "no pvpython (Debian: apt-get install paraview python3-paraview xvfb, see tools/paraview-check.sh)"
if command -v xvfb-run >/dev/null; then
  display=(xvfb-run -a)
elif [ -n "${DISPLAY:-}" ]; then
  display=()
else
  unavailable "no xvfb-run and no DISPLAY"
fi
if ! "${display[@]}" "$pvpython" -c "import paraview.simple" >/dev/null 2>&1; then
  unavailable "$pvpython cannot import paraview.simple (python3-paraview missing?)"
fi
[ -x "$octometric" ] || { echo "paraview test: no $octometric (build first)" >&2; exit 1; }
[ -f "$case_dir/input.stl" ] || { echo "paraview test: no case $case_dir" >&2; exit 1; }

out="$(mktemp -d "${TMPDIR:-/tmp}/octometric-paraview.XXXXXX")"
fail() {
  echo "paraview test: $* (output kept in $out)" >&2
  exit 1
}

"$octometric" run "$case_dir/input.stl" --out "$out" --config "$case_dir/case.ini" -q \
  || fail "octometric run failed"
[ -f "$out/metric.vtu" ] || fail "no metric.vtu"
render() {
  "${display[@]}" "$pvpython" "$source_dir/tools/paraview_metric.py" \
    "$out/metric.vtu" "$out/metric.png"
}
render
rc=$?
if ((rc >= 128)); then
  # Killed by a signal: seen once as an abort in vtkXOpenGLRenderWindow::CreateAWindow
  # when the X server xvfb-run started was not ready; try once more.
  echo "paraview test: pvpython died with status $rc; retrying once" >&2
  render
  rc=$?
fi
((rc == 0)) || fail "paraview_metric.py failed (status $rc)"
[ -s "$out/metric.png" ] || fail "no metric.png"
# Plain zlib/struct, so Debian's /usr/bin/python3 reads it whether python3-vtk9 is there
# or not (a pyenv or venv python3 earlier on PATH would do as well).
python=/usr/bin/python3
[ -x "$python" ] || python="$(command -v python3)"
"$python" "$source_dir/tests/paraview/check_png.py" "$out/metric.png" \
  || fail "metric.png is blank or not a picture"
rm -rf "$out"
echo "paraview test: $case_name metric.png passed"
