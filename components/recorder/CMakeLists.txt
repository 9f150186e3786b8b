# stiction::recorder — records every lane's topics (reliable, keep-all) and
# writes one CSV per topic and lane.
# What a lane's recording keeps and when a recording is complete has no DDS
# (only the wire types): its own target, unit-tested without a participant.
add_library(stiction_lane_recording src/lane_recording.cc)
add_library(stiction::lane_recording ALIAS stiction_lane_recording)
target_include_directories(stiction_lane_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(stiction_lane_recording PUBLIC cxx_std_17)
target_link_libraries(stiction_lane_recording PUBLIC stiction_idl PRIVATE stiction_warnings)

add_library(stiction_recorder src/recorder_node.cc)
add_library(stiction::recorder ALIAS stiction_recorder)
target_include_directories(stiction_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(stiction_recorder PUBLIC cxx_std_17)
target_link_libraries(stiction_recorder PUBLIC stiction_dds PRIVATE stiction_lane_recording
                                                                   stiction_warnings)
