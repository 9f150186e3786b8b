# A program outside the stiction tree that uses the installed package:
#   cmake -S tests/install/consumer -B B -DCMAKE_PREFIX_PATH=PREFIX && cmake --build B
cmake_minimum_required(VERSION 3.22)
project(stiction_consumer LANGUAGES CXX)

find_package(stiction 0.1 REQUIRED)

add_executable(stiction_consumer main.cc)
target_link_libraries(stiction_consumer PRIVATE stiction::core stiction::config
                                                         stiction::identification)
