# stiction::io — files that are not configuration: the atomic file writer
# (PATH.partial renamed into place), the input-path check (no directory, FIFO
# or device), the numeric CSV table reader and the lane CSV column format.
# Depends on core (ConfigError, LaneSample); no YAML. components/dds links it
# for the wire CSVs it writes, stiction::config for its input-path check.
add_library(stiction_io
  src/atomic_file.cc
  src/csv_table.cc
  src/input_file.cc
)
add_library(stiction::io ALIAS stiction_io)
target_include_directories(stiction_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(stiction_io PUBLIC cxx_std_17)
target_link_libraries(stiction_io PUBLIC stiction_core PRIVATE $<BUILD_INTERFACE:stiction_warnings>)
set_target_properties(stiction_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
