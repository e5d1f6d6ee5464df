add_executable(octometric main.cpp command_line.cpp)
target_link_libraries(octometric PRIVATE octometric::octometric Boost::program_options
                                         octometric_warnings)
install(TARGETS octometric RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
