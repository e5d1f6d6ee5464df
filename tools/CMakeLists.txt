# Case generators and benchmark drivers.
add_executable(make_shape make_shape.cpp)
target_link_libraries(make_shape PRIVATE octometric::shapes octometric::surface
                                         octometric_warnings)
if(OCTOMETRIC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
