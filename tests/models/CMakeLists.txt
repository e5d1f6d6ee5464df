# The real third-party models of ../shared/models/: skipped (exit 77) when absent.
add_executable(test_models test_models.cpp test_models_octree.cpp)
target_link_libraries(test_models PRIVATE Catch2::Catch2 octometric::octometric
                                          octometric_warnings)
target_compile_definitions(test_models PRIVATE
  OCTOMETRIC_MODELS_DIR="${PROJECT_SOURCE_DIR}/../shared/models"
  OCTOMETRIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(test_models TEST_PREFIX "models: " PROPERTIES LABELS "models"
                     SKIP_RETURN_CODE 77)

# The hex stage on every model (test_models_hex.cpp): its own executable for its label,
# `nightly` as well, since the whole pipeline on the 19 models takes about 2 minutes.
add_executable(test_models_hex test_models_hex.cpp)
target_link_libraries(test_models_hex PRIVATE Catch2::Catch2 octometric::octometric
                                              octometric_warnings)
target_compile_definitions(test_models_hex PRIVATE
  OCTOMETRIC_MODELS_DIR="${PROJECT_SOURCE_DIR}/../shared/models"
  OCTOMETRIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Each test case registered directly (catch_discover_tests would split the label list).
add_test(NAME "models: the hex stage on every shared model"
         COMMAND test_models_hex "every shared model's 16^3 overlay grid relocates without inverting inside")
set_tests_properties("models: the hex stage on every shared model"
                     PROPERTIES LABELS "models;nightly" SKIP_RETURN_CODE 77 TIMEOUT 900)
# The body-fitted mesh of every closed model at the field's size: about 8 minutes on 2 cores.
add_test(NAME "models: the body-fitted mesh of every closed shared model"
         COMMAND test_models_hex "every closed shared model gets a body-fitted mesh with no inverted hex")
set_tests_properties("models: the body-fitted mesh of every closed shared model"
                     PROPERTIES LABELS "models;nightly" SKIP_RETURN_CODE 77 TIMEOUT 2400)
