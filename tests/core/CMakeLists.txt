# Unit tests of stiction::core: one executable per unit, run by ctest.
# LOADS_CONFIG: the test runs core on shipped config files, read with
# stiction::config. NEEDS_FIT: it loads shipped scenarios whose model lanes
# read fitted files, so it runs after the identification fixture and is told
# where it wrote.
function(stiction_core_test name)
  cmake_parse_arguments(ARG "NEEDS_FIT;LOADS_CONFIG" "" "" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE stiction_core stiction_test_support GTest::gtest_main
                                        stiction_warnings)
  if(ARG_LOADS_CONFIG)
    target_link_libraries(${name} PRIVATE stiction_config)
  endif()
  target_compile_definitions(${name} PRIVATE STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  if(ARG_NEEDS_FIT)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit
                                                         FIXTURES_REQUIRED fitted_friction
                                                         ENVIRONMENT "${STICTION_TEST_FIT_DIR_ENV}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
  endif()
endfunction()

stiction_core_test(friction_test)
stiction_core_test(joint_test)
stiction_core_test(unmodelled_friction_test LOADS_CONFIG)
stiction_core_test(trajectory_test)
stiction_core_test(srwnn_test LOADS_CONFIG)
stiction_core_test(closed_loop_test NEEDS_FIT LOADS_CONFIG)
stiction_core_test(compensator_test)
stiction_core_test(pd_coulomb_test LOADS_CONFIG)
stiction_core_test(long_run_test LOADS_CONFIG)
stiction_core_test(metrics_test)
stiction_core_test(number_text_test)
