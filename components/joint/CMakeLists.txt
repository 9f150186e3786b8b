# stiction::joint — the simulated joint as a DDS participant: the core plant,
# its state writer and command reader, the lockstep and real-time loops, and
# its ROS 2 mirror (sensor_msgs/msg/JointState on rt/joint_states).

# The command gate (which wire commands are applied, the safe state): plain
# values, no DDS, so the unit tests and the fuzzer link it alone.
add_library(stiction_command_gate src/command_gate.cc)
add_library(stiction::command_gate ALIAS stiction_command_gate)
target_include_directories(stiction_command_gate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(stiction_command_gate PUBLIC cxx_std_17)
# core: the planned-torque horizon's length (core::kCommandHorizon), no code.
target_link_libraries(stiction_command_gate PUBLIC stiction_core PRIVATE stiction_warnings)

# One simulated joint of a joint process (plant + gate + counters + its state
# message): no DDS participant, so its unit tests run without one.
add_library(stiction_joint_lane src/joint_lane.cc src/ros_effort_command.cc)
add_library(stiction::joint_lane ALIAS stiction_joint_lane)
target_include_directories(stiction_joint_lane PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(stiction_joint_lane PUBLIC cxx_std_17)
target_link_libraries(stiction_joint_lane PUBLIC stiction_core stiction_command_gate stiction_idl
                                          PRIVATE stiction_warnings)

add_library(stiction_joint src/joint_node.cc src/ros_joint_states.cc)
add_library(stiction::joint ALIAS stiction_joint)
target_include_directories(stiction_joint PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(stiction_joint PUBLIC cxx_std_17)
target_link_libraries(stiction_joint PUBLIC stiction_core stiction_dds stiction_joint_lane
                                     PRIVATE stiction_ros2_idl stiction_warnings)
