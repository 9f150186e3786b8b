# stiction::core — pure computation: parameters, friction, the joint plant,
# trajectories, compensators (their params and Validate()), metrics and the
# in-process runner. No DDS, no files, no YAML, no clock, no threads, no
# logging sinks. Configuration files are read and written by stiction::config
# (components/config), CSV and atomic files by stiction::io (components/io);
# both depend on this target, never the other way.
add_library(stiction_core
  src/compensator.cc
  src/compensator_params.cc
  src/friction.cc
  src/joint.cc
  src/metrics.cc
  src/model_compensator.cc
  src/number_text.cc
  src/pd_coulomb.cc
  src/scenario.cc
  src/srwnn.cc
  src/trajectory.cc
  src/unmodelled_friction.cc
  src/validate.cc
)
add_library(stiction::core ALIAS stiction_core)
target_include_directories(stiction_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(stiction_core PUBLIC cxx_std_17)
target_link_libraries(stiction_core PRIVATE $<BUILD_INTERFACE:stiction_warnings>)
set_target_properties(stiction_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
