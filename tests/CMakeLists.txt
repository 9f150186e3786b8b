find_package(GTest REQUIRED)
include(GoogleTest)

# The model lanes of the shipped scenarios read fitted_*.yaml from the fit
# directory (`fit:`), made by the identification pipeline itself (excite →
# fit) into the build tree (tests write nothing into the source tree); every
# test that loads those scenarios requires this fixture and is told where it is
# (STICTION_FIT_DIR). The fixture makes only the two fits the lanes read
# (release: 2 s; ASan: 11 s); identify_all_fits runs the whole documented job
# (release: 22 s; under ASan the two trajectory fits alone ran past 300 s, so
# the sanitizer presets leave it out: FitFriction.* run the same fits' code).
set(STICTION_TEST_FIT_DIR "${CMAKE_BINARY_DIR}/test-fits")
set(STICTION_TEST_FIT_DIR_ENV "STICTION_FIT_DIR=${STICTION_TEST_FIT_DIR}")
add_test(NAME identify_nominal_joint
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/identify.sh ${CMAKE_BINARY_DIR} inproc
                 ${STICTION_TEST_FIT_DIR} lanes)
set_tests_properties(identify_nominal_joint PROPERTIES FIXTURES_SETUP fitted_friction
                                                       LABELS unit TIMEOUT 300)
add_test(NAME identify_all_fits
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/identify.sh ${CMAKE_BINARY_DIR} inproc
                 ${CMAKE_BINARY_DIR}/test-fits-all all)
set_tests_properties(identify_all_fits PROPERTIES LABELS unit TIMEOUT 300)

# Helpers every test may use (tests/support): the temporary-directory fixture,
# the real-time host check.
add_library(stiction_test_support INTERFACE)
target_include_directories(stiction_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(stiction_test_support INTERFACE GTest::gtest)

add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(cli)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/identification/CMakeLists.txt)
  add_subdirectory(identification)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds/CMakeLists.txt)
  add_subdirectory(dds)
endif()
add_subdirectory(joint)
add_subdirectory(controller)
add_subdirectory(recorder)
add_subdirectory(fuzz)
add_subdirectory(nodes)
add_subdirectory(deployment)
add_subdirectory(ecosystem)
if(STICTION_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The installed package: `cmake --install` into a temporary prefix, then a
# consumer project built against it with find_package(stiction).
add_test(NAME install_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_consumer_test.sh
                 ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_consumer PROPERTIES LABELS unit TIMEOUT 600)
