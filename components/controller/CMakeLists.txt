# stiction::controller — one compensator as a DDS participant: reads joint
# state, writes torque commands and compensator diagnostics.
add_library(stiction_controller src/lane_controller.cc src/controller_node.cc)
target_include_directories(stiction_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(stiction_controller PUBLIC cxx_std_17)
target_link_libraries(stiction_controller PUBLIC stiction_core stiction_dds
                                          PRIVATE stiction_warnings)
