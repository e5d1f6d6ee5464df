cmake_minimum_required(VERSION 3.20)
project(octometric VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OCTOMETRIC_BUILD_TESTS "Build the Catch2 test suite" ON)
option(OCTOMETRIC_BUILD_BENCH "Build the benchmark drivers in tools/bench" ON)
option(OCTOMETRIC_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3.10 REQUIRED)
# IOExodus brings in netCDF and HDF5, whose find modules try-compile C.
enable_language(C)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOGeometry
             IOExodus FiltersCore)

# Warnings for our own targets only (VTK's and Eigen's headers come in as SYSTEM).
add_library(octometric_warnings INTERFACE)
target_compile_options(octometric_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                     -Wnon-virtual-dtor)
if(OCTOMETRIC_SANITIZE)
  target_compile_options(octometric_warnings INTERFACE -fsanitize=address,undefined
                                                       -fno-omit-frame-pointer
                                                       -fno-sanitize-recover=all)
  target_link_options(octometric_warnings INTERFACE -fsanitize=address,undefined)
endif()
install(TARGETS octometric_warnings EXPORT octometricTargets)

include(cmake/OctometricModule.cmake)

add_subdirectory(src)
add_subdirectory(apps)
add_subdirectory(tools)
if(OCTOMETRIC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

install(EXPORT octometricTargets NAMESPACE octometric:: FILE octometricTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/octometric)
configure_package_config_file(cmake/octometricConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/octometricConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/octometric)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/octometricConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/octometricConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/octometricConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/octometric)
