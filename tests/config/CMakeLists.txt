# Unit tests of stiction::config: the strict reader and the loaders of config/
# (errors with file and line), the compensator files written and read back.
# NEEDS_FIT: as in tests/core (shipped scenarios whose model lanes read fits).
function(stiction_config_test name)
  cmake_parse_arguments(ARG "NEEDS_FIT" "" "" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE stiction_config stiction_test_support GTest::gtest_main
                                        stiction_warnings)
  target_compile_definitions(${name} PRIVATE
    STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    STICTION_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(ARG_NEEDS_FIT)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit
                                                         FIXTURES_REQUIRED fitted_friction
                                                         ENVIRONMENT "${STICTION_TEST_FIT_DIR_ENV}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS unit)
  endif()
endfunction()

stiction_config_test(config_test NEEDS_FIT)
stiction_config_test(config_writers_test)
