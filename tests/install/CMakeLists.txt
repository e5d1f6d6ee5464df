# Installs the build into a temporary prefix and builds a tiny consumer project with
# find_package(octometric), then runs it.
add_test(NAME "install: consumer project builds against the installed package"
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix
                 -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DCONSUMER_BUILD=${CMAKE_CURRENT_BINARY_DIR}/consumer-build
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
set_tests_properties("install: consumer project builds against the installed package"
                     PROPERTIES LABELS "install" TIMEOUT 600)
