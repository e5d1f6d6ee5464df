# The ParaView picture of the metric field (tools/paraview_metric.py) on wj-medium:
# label `nightly`, so `ctest -LE nightly` (tools/test.sh) never runs it. Skipped (77)
# where pvpython cannot run; tools/paraview-check.sh installs ParaView and runs it.
add_test(NAME "paraview: metric ellipsoids of wj-medium render to a PNG"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_paraview_test.sh
                 $<TARGET_FILE:octometric> ${PROJECT_SOURCE_DIR} wj-medium)
set_tests_properties("paraview: metric ellipsoids of wj-medium render to a PNG"
                     PROPERTIES LABELS "nightly;paraview" SKIP_RETURN_CODE 77 TIMEOUT 900)
