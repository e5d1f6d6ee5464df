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
