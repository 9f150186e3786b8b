# Tests of the `stiction` command as a user runs it: real process, real files.
add_executable(cli_test cli_test.cc field_flags_test.cc report_test.cc)
target_link_libraries(cli_test PRIVATE stiction_cli stiction_test_support nlohmann_json::nlohmann_json
                                       GTest::gtest_main stiction_warnings)
target_compile_definitions(cli_test PRIVATE
  STICTION_BINARY="$<TARGET_FILE:stiction>"
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  STICTION_FIXTURE_FIT_DIR="${STICTION_TEST_FIT_DIR}")
add_dependencies(cli_test stiction)
gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit
                                                    FIXTURES_REQUIRED fitted_friction
                                                    ENVIRONMENT "${STICTION_TEST_FIT_DIR_ENV}")

# The catalogue of bad input: the real binary on bad files and arguments, one
# ctest test per case (README "Bad input").
add_executable(bad_input_catalogue_test bad_input_catalogue_test.cc)
target_link_libraries(bad_input_catalogue_test PRIVATE stiction_dds GTest::gmock GTest::gtest_main
                                                       stiction_warnings)
target_compile_definitions(bad_input_catalogue_test PRIVATE
  STICTION_BINARY="$<TARGET_FILE:stiction>"
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(bad_input_catalogue_test stiction)
gtest_discover_tests(bad_input_catalogue_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit
                                                                  TIMEOUT 60)

# `stiction compare --suite` on a copy of config/ (in process, short durations).
add_executable(suite_test suite_test.cc)
target_link_libraries(suite_test PRIVATE stiction_cli nlohmann_json::nlohmann_json GTest::gmock
                                         GTest::gtest_main stiction_warnings)
target_compile_definitions(suite_test PRIVATE
  STICTION_BINARY="$<TARGET_FILE:stiction>"
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(suite_test stiction)
gtest_discover_tests(suite_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)

# The shipped suite with --short, its DDS real-time entry included.
add_executable(suite_integration_test suite_integration_test.cc)
target_link_libraries(suite_integration_test PRIVATE stiction_dds nlohmann_json::nlohmann_json
                                                     GTest::gmock GTest::gtest_main
                                                     stiction_warnings)
target_compile_definitions(suite_integration_test PRIVATE STICTION_BINARY="$<TARGET_FILE:stiction>")
add_dependencies(suite_integration_test stiction)
gtest_discover_tests(suite_integration_test DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS integration TIMEOUT 200 RUN_SERIAL TRUE
                                FIXTURES_REQUIRED fitted_friction
                                ENVIRONMENT "${STICTION_TEST_FIT_DIR_ENV}")

# `stiction fit` on the shipped example drive logs, with --plots (gnuplot) and --joint-out.
add_executable(fit_drive_log_test fit_drive_log_test.cc)
target_link_libraries(fit_drive_log_test PRIVATE stiction_config GTest::gtest_main stiction_warnings)
target_compile_definitions(fit_drive_log_test PRIVATE
  STICTION_BINARY="$<TARGET_FILE:stiction>"
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(fit_drive_log_test stiction)
gtest_discover_tests(fit_drive_log_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit TIMEOUT 180)

# `stiction bench latency --reference ddsperf` (two processes and Cyclone's ddsperf).
add_executable(bench_latency_test bench_latency_test.cc)
target_link_libraries(bench_latency_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main
                                                 stiction_warnings)
target_compile_definitions(bench_latency_test PRIVATE STICTION_BINARY="$<TARGET_FILE:stiction>")
add_dependencies(bench_latency_test stiction)
gtest_discover_tests(bench_latency_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration TIMEOUT 180)

# `stiction bench topics` (issue 15): per-lane against keyed topics, two processes per layout.
add_executable(bench_topics_test bench_topics_test.cc)
target_link_libraries(bench_topics_test PRIVATE stiction_dds stiction_bench_idl nlohmann_json::nlohmann_json
                                                GTest::gtest_main stiction_warnings)
target_compile_definitions(bench_topics_test PRIVATE STICTION_BINARY="$<TARGET_FILE:stiction>")
add_dependencies(bench_topics_test stiction)
gtest_discover_tests(bench_topics_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration TIMEOUT 180)

# `stiction tune` on paper.yaml (issue 18): the tuned lanes read back by compare.
add_executable(tune_command_test tune_command_test.cc)
target_link_libraries(tune_command_test PRIVATE stiction_config nlohmann_json::nlohmann_json GTest::gmock
                                        GTest::gtest_main stiction_warnings)
target_compile_definitions(tune_command_test PRIVATE
  STICTION_BINARY="$<TARGET_FILE:stiction>"
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(tune_command_test stiction)
gtest_discover_tests(tune_command_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit TIMEOUT 180
                                                   FIXTURES_REQUIRED fitted_friction
                                                   ENVIRONMENT "${STICTION_TEST_FIT_DIR_ENV}")
