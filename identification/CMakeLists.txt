# stiction::identification — offline Ceres fitting of friction models from
# recorded runs, and the identification experiments. Depends on core, and
# privately on io (lane CSVs, drive logs) and config (the fitted YAML is
# written with its scalar writers); never on Fast DDS. Also `stiction tune`'s
# gain search (NLopt's BOBYQA on closed-loop runs of core's plant).
add_library(stiction_identification
  src/drive_log.cc
  src/excitation_plan.cc
  src/experiments.cc
  src/fit.cc
  src/fit_adequacy.cc
  src/fit_report.cc
  src/fit_views.cc
  src/model_selection.cc
  src/recording.cc
  src/tune.cc
  src/twin.cc
)
add_library(stiction::identification ALIAS stiction_identification)
target_include_directories(stiction_identification PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(stiction_identification PUBLIC cxx_std_17)
target_link_libraries(stiction_identification
  PUBLIC stiction_core Ceres::ceres
  PRIVATE stiction_config stiction_io Eigen3::Eigen NLopt::nlopt $<BUILD_INTERFACE:stiction_warnings>)
set_target_properties(stiction_identification PROPERTIES POSITION_INDEPENDENT_CODE ON)
