cmake_minimum_required(VERSION 3.22)
project(stiction VERSION 0.1.0 LANGUAGES CXX)

# Every binary lands in build/bin so the README and the tests can find it.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ccache, when installed (scripts/install-deps.sh installs it): the four builds
# of a CI run (release, ASan, TSan, fuzz) and every clean clone of the same
# commit share one cache. Paths are hashed relative to the source tree
# (CCACHE_BASEDIR, no working directory in the hash), so a clone elsewhere hits
# the objects of the last one. STICTION_CCACHE=OFF builds without it.
option(STICTION_CCACHE "Compile through ccache when it is installed" ON)
find_program(STICTION_CCACHE_PROGRAM ccache)
if(STICTION_CCACHE AND STICTION_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER
      ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=true
      CCACHE_MAXSIZE=20G ${STICTION_CCACHE_PROGRAM})
endif()

option(STICTION_BUILD_TESTS "Build the GoogleTest suites" ON)
option(STICTION_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(STICTION_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
option(STICTION_TSAN_CLOCKLOCK_SHIM
       "TSan builds: route pthread_mutex_clocklock through TSan (tests/sanitizers/tsan_clocklock_shim.cc)"
       OFF)
if(STICTION_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "STICTION_BUILD_FUZZERS needs clang (libFuzzer); use the `fuzz` preset")
endif()

# Warnings live on an INTERFACE target that every project target links.
add_library(stiction_warnings INTERFACE)
target_compile_options(stiction_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                                   -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion)

find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Ceres REQUIRED)
# NLopt: Debian libnlopt-dev ships NLoptConfig.cmake (target NLopt::nlopt, the C API nlopt.h).
find_package(NLopt REQUIRED CONFIG)

include(GNUInstallDirs)
# Where an installed `stiction` finds config/, relative to PREFIX.
set(STICTION_INSTALL_CONFIG_DIR ${CMAKE_INSTALL_DATADIR}/stiction/config)

if(STICTION_TSAN_CLOCKLOCK_SHIM)
  # Linked to every target defined below, ahead of libc and Fast DDS.
  add_library(stiction_tsan_clocklock_shim SHARED tests/sanitizers/tsan_clocklock_shim.cc)
  link_libraries($<BUILD_INTERFACE:stiction_tsan_clocklock_shim>)
endif()
add_subdirectory(components/core)
add_subdirectory(components/io)
add_subdirectory(components/config)
add_subdirectory(identification)

# The DDS layer: wire types from idl/ (fastddsgen at build time) and the thin
# Fast DDS layer. Only components/dds and the nodes include Fast DDS headers.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/idl/CMakeLists.txt)
  add_subdirectory(idl)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/components/dds/CMakeLists.txt)
  add_subdirectory(components/dds)
endif()

add_subdirectory(components/joint)
add_subdirectory(components/controller)
add_subdirectory(components/recorder)
add_subdirectory(components/cli)

# `cmake --install`: the `stiction` binary, config/ (the binary finds it as
# PREFIX/share/stiction/config) and the CMake package `stiction` with
# stiction::core, stiction::io, stiction::config and stiction::identification.
# The DDS libraries are static and internal to the binary.
include(CMakePackageConfigHelpers)
set_target_properties(stiction_core PROPERTIES EXPORT_NAME core)
set_target_properties(stiction_config PROPERTIES EXPORT_NAME config)
set_target_properties(stiction_io PROPERTIES EXPORT_NAME io)
set_target_properties(stiction_identification PROPERTIES EXPORT_NAME identification)
install(TARGETS stiction RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS stiction_core stiction_io stiction_config stiction_identification
        EXPORT stictionTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY components/core/include/ components/io/include/ components/config/include/
                  identification/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY config/ DESTINATION ${STICTION_INSTALL_CONFIG_DIR})
set(stiction_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/stiction)
install(EXPORT stictionTargets NAMESPACE stiction:: DESTINATION ${stiction_cmake_dir})
configure_package_config_file(cmake/stictionConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/stictionConfig.cmake
                              INSTALL_DESTINATION ${stiction_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/stictionConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/stictionConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/stictionConfigVersion.cmake
        DESTINATION ${stiction_cmake_dir})

if(STICTION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(STICTION_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
