# A project that uses an installed sphereflake, as another project would: find_package and
# the exported targets, nothing from the source tree. Built by tests/scripts/install_consumer.sh.
cmake_minimum_required(VERSION 3.25)
project(sphereflake_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(sphereflake 0.1 REQUIRED)
add_executable(trace_two trace_two.cpp)
target_link_libraries(trace_two PRIVATE sphereflake::backends)
