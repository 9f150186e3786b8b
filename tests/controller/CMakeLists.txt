# Unit tests of the lane controller (no DDS).
add_executable(lane_controller_test lane_controller_test.cc)
# The joint's command gate: the in-process runs of late and missing commands
# go through the joint's own rule.
target_link_libraries(lane_controller_test PRIVATE stiction_lane_controller stiction_config
                                                   stiction_command_gate GTest::gtest_main
                                                   stiction_warnings)
target_compile_definitions(lane_controller_test PRIVATE
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
gtest_discover_tests(lane_controller_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)

# The ROS 2 JointState → lanes mapping (no DDS).
add_executable(joint_state_map_test joint_state_map_test.cc)
target_link_libraries(joint_state_map_test PRIVATE stiction_lane_controller GTest::gtest_main
                                                   stiction_warnings)
gtest_discover_tests(joint_state_map_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)

# The ROS 2 controller's lanes as one group (no DDS).
add_executable(joint_group_controller_test joint_group_controller_test.cc)
target_link_libraries(joint_group_controller_test PRIVATE stiction_lane_controller GTest::gtest_main
                                                          stiction_warnings)
gtest_discover_tests(joint_group_controller_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
