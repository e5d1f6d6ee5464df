# The command line (everything but main) is a library: the tool and the benchmark drivers
# that read the cases' INI files through the tool's own parser link it.
add_library(octometric_cli STATIC command_line.cpp commands.cpp option_values.cpp suggest.cpp
                                  stage_options_geometry.cpp stage_options_sizing.cpp
                                  stage_options_field.cpp stage_options_mesh.cpp)
target_include_directories(octometric_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(octometric_cli PUBLIC octometric::octometric Boost::program_options
                                     PRIVATE octometric_warnings)

add_executable(octometric main.cpp)
target_link_libraries(octometric PRIVATE octometric_cli OpenMP::OpenMP_CXX octometric_warnings)
install(TARGETS octometric RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# tools/bench compiles command_line.cpp into bench_hex and bench_sizing; the rest of the
# command line comes from octometric_cli (tools/ is added after apps/, hence deferred).
