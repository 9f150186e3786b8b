# Fuzz targets: the YAML config loaders, the CSV readers and the joint's
# command path. With STICTION_BUILD_FUZZERS=ON (clang, the `fuzz` preset) they
# are libFuzzer binaries (scripts/fuzz.sh runs them, bounded); otherwise each
# is built with a replay main and ctest runs it once over its seed corpus in
# tests/fuzz/corpus/<target>/.

function(stiction_fuzz_target name)
  if(STICTION_BUILD_FUZZERS)
    add_executable(${name} ${name}.cc)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${name}.cc fuzz_replay_main.cc)
    add_test(NAME ${name}.ReplaysSeedCorpus
             COMMAND ${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(${name}.ReplaysSeedCorpus PROPERTIES LABELS unit TIMEOUT 120)
  endif()
  target_link_libraries(${name} PRIVATE ${ARGN} stiction_warnings)
endfunction()

stiction_fuzz_target(fuzz_config_yaml stiction_config)
stiction_fuzz_target(fuzz_lane_csv stiction_identification stiction_io)
stiction_fuzz_target(fuzz_joint_command stiction_command_gate stiction_core stiction_idl)
