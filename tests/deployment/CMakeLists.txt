# Secure and multi-host deployment (issue 7): real `stiction` processes with
# DDS Security (keys made by config/security/make-security.sh in a temp dir),
# and joint/controller in separate network namespaces (veth, made and removed
# by the tests; skipped with the reason when not root or without `ip netns`).
add_executable(deployment_test deployment_test.cc)
target_link_libraries(deployment_test PRIVATE stiction_cli stiction_dds nlohmann_json::nlohmann_json
                                              GTest::gtest_main stiction_warnings)
target_compile_definitions(deployment_test PRIVATE
  STICTION_BINARY="$<TARGET_FILE:stiction>"
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  STICTION_MAKE_SECURITY="${PROJECT_SOURCE_DIR}/config/security/make-security.sh")
add_dependencies(deployment_test stiction)
# RUN_SERIAL: the secure tests run up to five authenticating participants
# (ECDSA/DH handshakes, AES-GCM on every message), which on 2 cores starved the
# SCHED_FIFO real-time lanes of SuiteIntegration.ShippedSuiteShortWritesEveryRun
# into a discovery timeout when both ran at once (3 of 3 runs).
gtest_discover_tests(deployment_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS integration TIMEOUT 240
                                                          RUN_SERIAL TRUE)
