# stiction::core — pure computation: parameters, friction, the joint plant,
# trajectories, compensators, metrics and the in-process runner.
# No DDS, no clock, no threads, no logging sinks.
add_library(stiction_core
  src/atomic_file.cc
  src/compensator.cc
  src/compensator_registry.cc
  src/compensators/model_config.cc
  src/compensators/pd_config.cc
  src/compensators/pd_coulomb_config.cc
  src/compensators/srwnn_config.cc
  src/compensators/torque_profile_config.cc
  src/config.cc
  src/config_writers.cc
  src/csv_table.cc
  src/friction.cc
  src/input_file.cc
  src/joint.cc
  src/metrics.cc
  src/model_compensator.cc
  src/pd_coulomb.cc
  src/scenario.cc
  src/srwnn.cc
  src/strict_yaml.cc
  src/trajectory.cc
  src/unmodelled_friction.cc
  src/validate.cc
)
add_library(stiction::core ALIAS stiction_core)
target_include_directories(stiction_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(stiction_core PUBLIC cxx_std_17)
# yaml-cpp is public: strict_yaml.h, the config readers' header, includes it.
target_link_libraries(stiction_core PUBLIC yaml-cpp PRIVATE $<BUILD_INTERFACE:stiction_warnings>)
set_target_properties(stiction_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
