# The DDS nodes as a user runs them: real `stiction` processes on real Fast DDS
# participants, each test with its own pid-based domain id and topic suffix,
# every process stopped by the test (ProcessGroup), every wait bounded.
add_executable(nodes_test nodes_test.cc)
target_link_libraries(nodes_test PRIVATE stiction_process_group stiction_io stiction_dds nlohmann_json::nlohmann_json
                                         GTest::gtest_main stiction_warnings)
target_compile_definitions(nodes_test PRIVATE
  STICTION_BINARY="$<TARGET_FILE:stiction>"
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(nodes_test stiction)
gtest_discover_tests(nodes_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration TIMEOUT 180
                                                      FIXTURES_REQUIRED fitted_friction
                                                      ENVIRONMENT "${STICTION_TEST_FIT_DIR_ENV}"
                                                      RESOURCE_LOCK stiction_realtime_pair)

# Faults on the wire (issue 6): killed peers, injected loss, a rogue writer.
# Scenarios with pd lanes only: no fitted friction needed.
add_executable(fault_test fault_test.cc)
target_link_libraries(fault_test PRIVATE stiction_process_group stiction_config stiction_io stiction_dds nlohmann_json::nlohmann_json
                                         GTest::gtest_main stiction_warnings)
target_compile_definitions(fault_test PRIVATE
  STICTION_BINARY="$<TARGET_FILE:stiction>"
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(fault_test stiction)
# One at a time with nodes_test (RESOURCE_LOCK): each runs a real-time joint
# and controller (SCHED_FIFO as root), and two such pairs on 2 cores stall or
# starve each other past the command timeout.
gtest_discover_tests(fault_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration TIMEOUT 120
                                                       RESOURCE_LOCK stiction_realtime_pair)

# Real-time recovery (issue 13): stalls, SIGSTOP and restarts of real nodes,
# 18 s runs of two lanes at a time. RUN_SERIAL: the real-time lanes need the
# whole machine (README "Real-time capacity"). The sanitizer presets leave
# them out by name (^Recovery): 5–15× slower code cannot keep a 1 ms period.
add_executable(recovery_test recovery_test.cc)
target_link_libraries(recovery_test PRIVATE stiction_process_group stiction_config stiction_io stiction_dds GTest::gtest_main
                                            stiction_warnings)
target_compile_definitions(recovery_test PRIVATE
  STICTION_BINARY="$<TARGET_FILE:stiction>"
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(recovery_test stiction)
gtest_discover_tests(recovery_test DISCOVERY_TIMEOUT 30
                     PROPERTIES LABELS integration TIMEOUT 300 RUN_SERIAL TRUE
                                FIXTURES_REQUIRED fitted_friction
                                ENVIRONMENT "${STICTION_TEST_FIT_DIR_ENV}")

# Multi-lane joint and controller processes (issue 15): layouts, one lane's
# lost controller. RUN_SERIAL: four SCHED_FIFO processes need the machine (run
# beside another test, the lanes that keep their controller applied 97.5 %
# of their commands instead of 99.9 %).
add_executable(multilane_test multilane_test.cc)
target_link_libraries(multilane_test PRIVATE stiction_process_group stiction_io stiction_dds
                                             nlohmann_json::nlohmann_json GTest::gtest_main
                                             stiction_warnings)
target_compile_definitions(multilane_test PRIVATE
  STICTION_BINARY="$<TARGET_FILE:stiction>"
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(multilane_test stiction)
gtest_discover_tests(multilane_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration TIMEOUT 180
                                                          RUN_SERIAL TRUE)

# `stiction joint --interface ros2` (issue 16): driven by `stiction control
# --interface ros2` beside the native real-time loop, and fed bad ROS 2
# effort commands. Two real-time processes at a time: the real-time lock.
add_executable(ros2_joint_test ros2_joint_test.cc)
target_link_libraries(ros2_joint_test PRIVATE stiction_process_group stiction_io stiction_dds
                                              stiction_ros2_idl nlohmann_json::nlohmann_json
                                              GTest::gtest_main stiction_warnings)
target_compile_definitions(ros2_joint_test PRIVATE
  STICTION_BINARY="$<TARGET_FILE:stiction>"
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
add_dependencies(ros2_joint_test stiction)
gtest_discover_tests(ros2_joint_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration TIMEOUT 120
                                                           RESOURCE_LOCK stiction_realtime_pair)
