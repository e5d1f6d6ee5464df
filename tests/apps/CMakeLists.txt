# End-to-end runs of the command-line tool: exit codes, messages, outputs, cases.
add_executable(test_apps test_cli.cpp test_cli_octree.cpp test_cli_skeleton.cpp test_cli_metric.cpp test_cli_hex.cpp test_cli_hexfit.cpp test_cli_tet.cpp test_cli_sizing.cpp test_cli_options.cpp test_cases.cpp
                         cli_runner.cpp)
target_link_libraries(test_apps PRIVATE octometric_test_main octometric_warnings ${VTK_LIBRARIES})
target_compile_definitions(test_apps PRIVATE OCTOMETRIC_CLI="$<TARGET_FILE:octometric>")
add_dependencies(test_apps octometric)
catch_discover_tests(test_apps TEST_PREFIX "apps: " PROPERTIES LABELS "apps" SKIP_RETURN_CODE 77)
# wj-narrow with its body-fitted mesh, probed across its channels: about 5 minutes.
add_test(NAME "apps: wj-narrow's body-fitted mesh keeps its channels thin"
         COMMAND test_apps "wj-narrow's body-fitted mesh keeps its channels thin")
set_tests_properties("apps: wj-narrow's body-fitted mesh keeps its channels thin"
                     PROPERTIES LABELS "apps;nightly" TIMEOUT 1800)
