# Tests of stiction::identification: the strict CSV reader, the fits (parameter
# recovery from seeded synthetic data, failures, gradients) and the pipeline
# excite → fit → model compensator in closed loop.
function(stiction_identification_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE stiction_identification stiction_config GTest::gtest_main
                                        stiction_warnings ${ARGN})
  target_compile_definitions(${name} PRIVATE STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
endfunction()

stiction_identification_test(recording_test stiction_cli)  # cli::LaneCsvWriter writes the CSVs
stiction_identification_test(fit_test)
stiction_identification_test(drive_log_test)
stiction_identification_test(fit_views_test)
stiction_identification_test(twin_test)
stiction_identification_test(joint_terms_test)
stiction_identification_test(continuous_time_test)
stiction_identification_test(model_selection_test)
stiction_identification_test(fit_adequacy_test)
stiction_identification_test(excitation_plan_test stiction_cli)  # excite --plan writes the files
stiction_identification_test(pipeline_test stiction_cli)  # the excite and fit commands
stiction_identification_test(mismatch_pipeline_test stiction_cli GTest::gmock)  # the same on config/joints/ mismatch joints

# excite over DDS (recorder + joint + controller processes), label integration.
add_executable(excite_over_dds_test excite_over_dds_test.cc)
target_link_libraries(excite_over_dds_test PRIVATE stiction_config stiction_dds GTest::gtest_main
                                                   GTest::gmock stiction_warnings)
target_compile_definitions(excite_over_dds_test PRIVATE
  STICTION_BINARY="$<TARGET_FILE:stiction>"
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(excite_over_dds_test stiction)
gtest_discover_tests(excite_over_dds_test DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS integration TIMEOUT 600)
stiction_identification_test(tune_test)
