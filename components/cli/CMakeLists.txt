# stiction::cli — the `stiction` command: report writing and the subcommands
# that wire core, identification, dds and the nodes together.
# Child processes started, watched and stopped as a group (compare over DDS,
# gnuplot, and the tests that start nodes): its own small target, so that a
# test needs no CLI to start a node.
add_library(stiction_process_group src/process_group.cc)
add_library(stiction::process_group ALIAS stiction_process_group)
target_include_directories(stiction_process_group PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(stiction_process_group PUBLIC cxx_std_17)
target_link_libraries(stiction_process_group PRIVATE stiction_warnings)

add_library(stiction_cli
  src/bench_command.cc
  src/bench_ping_pong.cc
  src/bench_topics.cc
  src/compare_command.cc
  src/figures.cc
  src/field_flags.cc
  src/fit_dir.cc
  src/fit_plots.cc
  src/suite.cc
  src/suite_plan.cc
  src/suite_report.cc
  src/transport.cc
  src/tune_command.cc
  src/dds_compare.cc
  src/node_commands.cc
  src/identify_commands.cc
  src/report.cc
  src/validators.cc
)
add_library(stiction::cli ALIAS stiction_cli)
target_include_directories(stiction_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(stiction_cli PUBLIC cxx_std_17)
target_compile_definitions(stiction_cli PRIVATE
  STICTION_DEFAULT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  STICTION_INSTALL_CONFIG_DIR="${STICTION_INSTALL_CONFIG_DIR}")
target_link_libraries(stiction_cli
  PUBLIC stiction_core stiction_config stiction_io stiction_identification stiction_joint stiction_controller
         stiction_recorder stiction_process_group spdlog::spdlog CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp stiction_bench_idl stiction_warnings)

add_executable(stiction src/main.cc)
target_compile_definitions(stiction PRIVATE STICTION_VERSION="${PROJECT_VERSION}")
target_link_libraries(stiction PRIVATE stiction_cli stiction_warnings)
