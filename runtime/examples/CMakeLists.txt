# Builds the example against an installed agv_runtime:
#   cmake -S runtime/examples -B build-example -DCMAKE_PREFIX_PATH=/path/to/prefix
cmake_minimum_required(VERSION 3.25)
project(agv_vehicle_loop LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(agv_runtime 0.1 REQUIRED)
add_executable(vehicle_loop vehicle_loop.cpp)
target_link_libraries(vehicle_loop PRIVATE agv::runtime)
