# Wire types: stiction.idl compiled by fastddsgen at build time. Nothing
# generated is committed; the generated sources live in the build tree.
#
# Consumers include <stiction/wire/stictionPubSubTypes.h> (and
# <stiction/wire/stiction.h> for the plain types).

find_program(STICTION_FASTDDSGEN fastddsgen REQUIRED)

set(stiction_idl_source ${CMAKE_CURRENT_SOURCE_DIR}/stiction.idl)
set(stiction_idl_include_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(stiction_idl_out_dir ${stiction_idl_include_dir}/stiction/wire)
set(stiction_idl_outputs
    ${stiction_idl_out_dir}/stiction.h
    ${stiction_idl_out_dir}/stiction.cxx
    ${stiction_idl_out_dir}/stictionPubSubTypes.h
    ${stiction_idl_out_dir}/stictionPubSubTypes.cxx)

# No -typeobject: the types are registered statically through their
# PubSubTypes, nothing needs DynamicTypes or type lookup.
add_custom_command(
  OUTPUT ${stiction_idl_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${stiction_idl_out_dir}
  COMMAND ${STICTION_FASTDDSGEN} -replace -d ${stiction_idl_out_dir} ${stiction_idl_source}
  DEPENDS ${stiction_idl_source}
  COMMENT "fastddsgen: generating wire types from stiction.idl"
  VERBATIM)

add_library(stiction_idl STATIC ${stiction_idl_outputs})
add_library(stiction::idl ALIAS stiction_idl)
set_target_properties(stiction_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_features(stiction_idl PUBLIC cxx_std_17)
# SYSTEM: the generated headers are not ours to fix; consumers compile with
# stiction_warnings and must not drown in warnings from generated code.
target_include_directories(stiction_idl SYSTEM PUBLIC $<BUILD_INTERFACE:${stiction_idl_include_dir}>)
target_link_libraries(stiction_idl PUBLIC fastcdr fastrtps PRIVATE stiction_warnings)

# ROS 2 types (idl/ros2/<package>/msg/<Type>.idl, named as rosidl names them
# on the wire) for the joint's ROS 2 mirror and for `stiction control
# --interface ros2` (JointState in, Float64MultiArray efforts out): a
# separate target, so the control-loop types above stay fixed-size and
# untouched. Each file is compiled on its own into
# generated_ros2/<package>/msg/, where the generated includes
# ("std_msgs/msg/Header.h") expect it. fastddsgen also writes the types a file
# includes next to it; only each file's own outputs are built.
set(stiction_ros2_idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/ros2)
set(STICTION_ROS2_IDL_DIR ${stiction_ros2_idl_dir} PARENT_SCOPE)
set(stiction_ros2_idl_types
    builtin_interfaces/msg/Time
    std_msgs/msg/Header
    sensor_msgs/msg/JointState
    std_msgs/msg/MultiArrayDimension
    std_msgs/msg/MultiArrayLayout
    std_msgs/msg/Float64MultiArray)
set(stiction_ros2_include_dir ${CMAKE_CURRENT_BINARY_DIR}/generated_ros2)
set(stiction_ros2_outputs)
set(stiction_ros2_depends)
foreach(type IN LISTS stiction_ros2_idl_types)
  get_filename_component(type_dir ${type} DIRECTORY)
  get_filename_component(type_name ${type} NAME)
  set(out_dir ${stiction_ros2_include_dir}/${type_dir})
  set(outputs ${out_dir}/${type_name}.h ${out_dir}/${type_name}.cxx
              ${out_dir}/${type_name}PubSubTypes.h ${out_dir}/${type_name}PubSubTypes.cxx)
  list(APPEND stiction_ros2_depends ${stiction_ros2_idl_dir}/${type}.idl)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    COMMAND ${STICTION_FASTDDSGEN} -replace -I ${stiction_ros2_idl_dir} -d ${out_dir}
            ${stiction_ros2_idl_dir}/${type}.idl
    DEPENDS ${stiction_ros2_depends}
    COMMENT "fastddsgen: generating the ROS 2 type ${type}"
    VERBATIM)
  list(APPEND stiction_ros2_outputs ${outputs})
endforeach()

add_library(stiction_ros2_idl STATIC ${stiction_ros2_outputs})
add_library(stiction::ros2_idl ALIAS stiction_ros2_idl)
set_target_properties(stiction_ros2_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_features(stiction_ros2_idl PUBLIC cxx_std_17)
target_include_directories(stiction_ros2_idl SYSTEM
                           PUBLIC $<BUILD_INTERFACE:${stiction_ros2_include_dir}>)
target_link_libraries(stiction_ros2_idl PUBLIC fastcdr fastrtps PRIVATE stiction_warnings)

# Keyed variants of JointState and TorqueCommand (lane_id as the key), for
# `stiction bench topics` only: the benchmark of per-lane topics against one
# keyed topic per kind (issue 15). A separate target, so the nodes' wire types
# above stay as they are.
set(stiction_bench_idl_source ${CMAKE_CURRENT_SOURCE_DIR}/bench/keyed_lanes.idl)
set(stiction_bench_idl_include_dir ${CMAKE_CURRENT_BINARY_DIR}/generated_bench)
set(stiction_bench_idl_out_dir ${stiction_bench_idl_include_dir}/stiction/bench_wire)
set(stiction_bench_idl_outputs
    ${stiction_bench_idl_out_dir}/keyed_lanes.h
    ${stiction_bench_idl_out_dir}/keyed_lanes.cxx
    ${stiction_bench_idl_out_dir}/keyed_lanesPubSubTypes.h
    ${stiction_bench_idl_out_dir}/keyed_lanesPubSubTypes.cxx)
# The plain ping/pong samples of `bench latency --reference fastdds`.
set(stiction_ping_pong_idl_source ${CMAKE_CURRENT_SOURCE_DIR}/bench/ping_pong.idl)
set(stiction_ping_pong_idl_outputs
    ${stiction_bench_idl_out_dir}/ping_pong.h
    ${stiction_bench_idl_out_dir}/ping_pong.cxx
    ${stiction_bench_idl_out_dir}/ping_pongPubSubTypes.h
    ${stiction_bench_idl_out_dir}/ping_pongPubSubTypes.cxx)
add_custom_command(
  OUTPUT ${stiction_ping_pong_idl_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${stiction_bench_idl_out_dir}
  COMMAND ${STICTION_FASTDDSGEN} -replace -d ${stiction_bench_idl_out_dir} ${stiction_ping_pong_idl_source}
  DEPENDS ${stiction_ping_pong_idl_source}
  COMMENT "fastddsgen: generating the benchmark's ping/pong types from ping_pong.idl"
  VERBATIM)
add_custom_command(
  OUTPUT ${stiction_bench_idl_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${stiction_bench_idl_out_dir}
  COMMAND ${STICTION_FASTDDSGEN} -replace -d ${stiction_bench_idl_out_dir} ${stiction_bench_idl_source}
  DEPENDS ${stiction_bench_idl_source}
  COMMENT "fastddsgen: generating the benchmark's keyed types from keyed_lanes.idl"
  VERBATIM)

add_library(stiction_bench_idl STATIC ${stiction_bench_idl_outputs} ${stiction_ping_pong_idl_outputs})
add_library(stiction::bench_idl ALIAS stiction_bench_idl)
set_target_properties(stiction_bench_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_features(stiction_bench_idl PUBLIC cxx_std_17)
target_include_directories(stiction_bench_idl SYSTEM
                           PUBLIC $<BUILD_INTERFACE:${stiction_bench_idl_include_dir}>)
target_link_libraries(stiction_bench_idl PUBLIC fastcdr fastrtps PRIVATE stiction_warnings)
