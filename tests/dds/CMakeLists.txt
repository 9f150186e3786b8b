# Tests of the DDS layer and the wire types.
#   stiction_dds_unit_test:        no DDS entities (box, profiles, types, waits)
#   stiction_dds_integration_test: real participants; ctest label `integration`
# Every ctest test runs in its own process with a pid-based domain id.

get_filename_component(stiction_qos_dir ${CMAKE_CURRENT_SOURCE_DIR}/../../config/qos ABSOLUTE)
set(stiction_dds_test_data_dir ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_executable(stiction_dds_unit_test
  latest_box_test.cc
  qos_profiles_test.cc
  realtime_memory_test.cc
  shutdown_signal_test.cc
  test_ids_test.cc
  waiter_test.cc
  wire_types_test.cc)
target_link_libraries(stiction_dds_unit_test PRIVATE stiction_dds GTest::gtest_main
                                                     stiction_warnings)
target_compile_definitions(stiction_dds_unit_test PRIVATE
  STICTION_QOS_DIR="${stiction_qos_dir}"
  STICTION_DDS_TEST_DATA_DIR="${stiction_dds_test_data_dir}")
gtest_discover_tests(stiction_dds_unit_test PROPERTIES LABELS unit)

add_executable(stiction_dds_integration_test
  endpoints_test.cc)
target_link_libraries(stiction_dds_integration_test PRIVATE stiction_dds GTest::gtest_main
                                                            stiction_warnings)
target_compile_definitions(stiction_dds_integration_test PRIVATE
  STICTION_QOS_DIR="${stiction_qos_dir}"
  STICTION_DDS_TEST_DATA_DIR="${stiction_dds_test_data_dir}")
gtest_discover_tests(stiction_dds_integration_test PROPERTIES LABELS integration TIMEOUT 60)
