# Unit tests of the recorder's lane recording and completion rule (no DDS).
add_executable(lane_recording_test lane_recording_test.cc)
target_link_libraries(lane_recording_test PRIVATE stiction_lane_recording GTest::gtest_main
                                                  stiction_warnings)
gtest_discover_tests(lane_recording_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
