# Google Benchmark targets: numbers for the closing notes and the README, never
# pass/fail. Run: build/bin/core_bench --benchmark_repetitions=5
find_package(benchmark REQUIRED)
add_executable(core_bench core_bench.cc)
target_link_libraries(core_bench PRIVATE stiction_core stiction_config benchmark::benchmark stiction_warnings)
target_compile_definitions(core_bench PRIVATE STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

add_executable(identification_bench identification_bench.cc)
target_link_libraries(identification_bench PRIVATE stiction_identification stiction_config
                                                   benchmark::benchmark
                                                   stiction_warnings)
target_compile_definitions(identification_bench PRIVATE
  STICTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
