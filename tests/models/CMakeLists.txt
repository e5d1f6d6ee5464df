# The real third-party models of ../shared/models/: skipped (exit 77) when absent.
add_executable(test_models test_models.cpp test_models_octree.cpp)
target_link_libraries(test_models PRIVATE Catch2::Catch2 octometric::octometric
                                          octometric_warnings)
target_compile_definitions(test_models PRIVATE
  OCTOMETRIC_MODELS_DIR="${PROJECT_SOURCE_DIR}/../shared/models"
  OCTOMETRIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(test_models TEST_PREFIX "models: " PROPERTIES LABELS "models"
                     SKIP_RETURN_CODE 77)
