find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(octometric_test_main STATIC test_main.cpp temp_dir.cpp)
target_link_libraries(octometric_test_main PUBLIC Catch2::Catch2 octometric::octometric)
target_include_directories(octometric_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(octometric_test_main PUBLIC
  OCTOMETRIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OCTOMETRIC_MODELS_DIR="${PROJECT_SOURCE_DIR}/../shared/models")

# One Catch2 executable per stage folder, test files mirroring src/<stage>/.
function(octometric_stage_tests stage)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${stage} ${sources})
  target_link_libraries(test_${stage} PRIVATE octometric_test_main octometric_warnings)
  catch_discover_tests(test_${stage} TEST_PREFIX "${stage}: "
                       PROPERTIES LABELS "${stage}" SKIP_RETURN_CODE 77)
endfunction()

foreach(stage core shapes surface curvature spatial octree skeleton metric sizing hexmesh tetmesh io pipeline)
  octometric_stage_tests(${stage})
endforeach()

add_subdirectory(apps)
add_subdirectory(models)
add_subdirectory(install)
add_subdirectory(paraview)

# The io tests read the written VTK files back with VTK's own readers.
if(TARGET test_io)
  target_link_libraries(test_io PRIVATE ${VTK_LIBRARIES})
endif()

# The repository is self-contained: no file points to DESIGN.md or the papers' text files
# outside it (doc/design.md holds the design; the papers are cited by author and year).
add_test(NAME "docs: no reference to design files outside the repository"
         COMMAND sh -c "! grep -rnI -e 'DESIGN\\.md' -e 'papers/[a-z-]*\\.txt' --exclude-dir=.git --exclude-dir='build*' --exclude-dir=out --exclude=CMakeLists.txt '${PROJECT_SOURCE_DIR}'")
set_tests_properties("docs: no reference to design files outside the repository" PROPERTIES LABELS docs)
