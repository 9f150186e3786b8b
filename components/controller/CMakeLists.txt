# stiction::controller — one compensator as a DDS participant: reads joint
# state, writes torque commands and compensator diagnostics.
# The lane controller (compensator + answer, restart, limit and re-entry
# rules) has no DDS: its own target, unit-tested without a participant.
add_library(stiction_lane_controller src/lane_controller.cc src/joint_state_map.cc
                                     src/joint_group_controller.cc)
add_library(stiction::lane_controller ALIAS stiction_lane_controller)
target_include_directories(stiction_lane_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(stiction_lane_controller PUBLIC cxx_std_17)
target_link_libraries(stiction_lane_controller PUBLIC stiction_core PRIVATE stiction_warnings)

add_library(stiction_controller src/controller_node.cc src/ros2_controller_node.cc)
add_library(stiction::controller ALIAS stiction_controller)
target_include_directories(stiction_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(stiction_controller PUBLIC cxx_std_17)
target_link_libraries(stiction_controller PUBLIC stiction_lane_controller stiction_core stiction_dds
                                          PRIVATE stiction_ros2_idl stiction_warnings)
