# Case generators and benchmark drivers.
add_executable(make_shape make_shape.cpp)
target_link_libraries(make_shape PRIVATE octometric::shapes octometric::surface
                                         octometric_warnings)
# Water-jacket-like test solids (cases/wj-*): implicit function, VTK contour + decimation.
add_executable(make_water_jacket make_water_jacket.cpp)
target_link_libraries(make_water_jacket PRIVATE octometric::surface ${VTK_LIBRARIES}
                                                octometric_warnings)
if(OCTOMETRIC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
