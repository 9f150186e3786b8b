# stiction::config — the configuration files: the strict YAML reader
# (StrictMap: unknown keys, duplicates, types, FILE:LINE errors), the loaders
# of config/ (joints, compensators, scenarios, fitted friction files), the
# section readers and writers, and the fit directory. Depends on core (it fills
# core's params structs and reports their Validate() errors at the key's line)
# and on io (the input-path check).
#
# The compensator registry lives here. A compensator is split along the same
# line as the rest: its class, Params and ValidateParams are core
# (core::CompensatorParams::Of<C> makes its configuration without any YAML);
# its YAML reader and writer are src/compensators/<kind>_config.cc here, and
# its one registration line is RegisteredCompensators() in
# src/compensator_registry.cc, keyed by the class's kType. The lists shown to
# users (--compensator, figures, docs) come from that registry.
add_library(stiction_config
  src/compensator_registry.cc
  src/compensators/model_config.cc
  src/compensators/pd_config.cc
  src/compensators/pd_coulomb_config.cc
  src/compensators/srwnn_config.cc
  src/compensators/torque_profile_config.cc
  src/config_files.cc
  src/config_writers.cc
  src/strict_yaml.cc
)
add_library(stiction::config ALIAS stiction_config)
target_include_directories(stiction_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(stiction_config PUBLIC cxx_std_17)
# yaml-cpp is public: strict_yaml.h, the section readers' header, includes it.
target_link_libraries(stiction_config PUBLIC stiction_core yaml-cpp
                                      PRIVATE stiction_io $<BUILD_INTERFACE:stiction_warnings>)
set_target_properties(stiction_config PROPERTIES POSITION_INDEPENDENT_CODE ON)
