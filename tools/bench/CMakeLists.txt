# Benchmark drivers: each writes a JSON report (see doc/benchmarks.md).
add_executable(bench_surface bench_surface.cpp)
target_link_libraries(bench_surface PRIVATE octometric::octometric ${VTK_LIBRARIES}
                                            octometric_warnings)
add_executable(bench_octree bench_octree.cpp)
target_link_libraries(bench_octree PRIVATE octometric::octometric octometric_warnings)
add_executable(bench_skeleton bench_skeleton.cpp)
target_link_libraries(bench_skeleton PRIVATE octometric::octometric octometric_warnings)
add_executable(bench_metric bench_metric.cpp)
target_link_libraries(bench_metric PRIVATE octometric::octometric ${VTK_LIBRARIES}
                                           octometric_warnings)
# Overlay hex relocation; reads the cases' case.ini through the tool's own parser.
add_executable(bench_hex bench_hex.cpp)
target_compile_definitions(bench_hex PRIVATE OCTOMETRIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_hex PRIVATE octometric_cli
                                        octometric_warnings)
# Size sources and exports; reads the cases' case.ini through the tool's own parser.
add_executable(bench_sizing bench_sizing.cpp)
target_compile_definitions(bench_sizing PRIVATE OCTOMETRIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_sizing PRIVATE octometric_cli
                                           octometric_warnings)
