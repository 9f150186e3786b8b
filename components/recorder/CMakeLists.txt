# stiction::recorder — records every lane's topics (reliable, keep-all) and
# writes one CSV per topic and lane.
add_library(stiction_recorder src/recorder_node.cc)
add_library(stiction::recorder ALIAS stiction_recorder)
target_include_directories(stiction_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(stiction_recorder PUBLIC cxx_std_17)
target_link_libraries(stiction_recorder PUBLIC stiction_dds PRIVATE stiction_warnings)
