# octometric_module(NAME SOURCES ... DEPENDS ... [PRIVATE_DEPENDS ...])
# One library per pipeline stage: target octometric_<name>, alias octometric::<name>,
# headers under src/<name>/ installed as include/octometric/<name>/.
function(octometric_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(octometric_${name} ${M_SOURCES})
  add_library(octometric::${name} ALIAS octometric_${name})
  set_target_properties(octometric_${name} PROPERTIES EXPORT_NAME ${name}
                                                      OUTPUT_NAME octometric_${name})
  target_include_directories(octometric_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/octometric>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(octometric_${name} PUBLIC ${M_DEPENDS}
                        PRIVATE octometric_warnings ${M_PRIVATE_DEPENDS})
  install(TARGETS octometric_${name} EXPORT octometricTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  file(GLOB headers ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/octometric/${name})
endfunction()
