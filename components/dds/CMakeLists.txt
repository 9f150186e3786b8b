# The thin Fast DDS layer: participant/endpoint RAII from XML profiles, typed
# readers and writers, the latest-sample box, WaitSet waits, shutdown signal.
add_library(stiction_dds
  src/endpoint_status.cc
  src/lane_topics.cc
  src/loop_timing.cc
  src/participant.cc
  src/qos_profiles.cc
  src/realtime_memory.cc
  src/shutdown_signal.cc
  src/test_ids.cc
  src/waiter.cc
  src/wire_csv.cc)
add_library(stiction::dds ALIAS stiction_dds)
target_include_directories(stiction_dds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(stiction_dds PUBLIC cxx_std_17)
target_link_libraries(stiction_dds
  PUBLIC stiction_idl fastrtps spdlog::spdlog
  PRIVATE stiction_io stiction_warnings)  # io: the wire CSVs are written atomically
