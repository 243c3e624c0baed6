cmake_minimum_required(VERSION 3.25)
project(agv_tentacle VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

option(AGV_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(AGV_BUILD_TRAINER "Build the trainer and the agv command" ON)
option(AGV_BUILD_TESTS "Build the tests" ON)
# AVX2 + FMA code (-march=haswell) when the building CPU has them: the vehicle
# or trainer machine builds its own binaries. (-march=native was measured
# slower on AVX-512 Xeons: wider vectors do not pay for 64-256 wide layers.)
# Turn off to build one binary for CPUs without AVX2.
option(AGV_AVX2 "Compile for AVX2 + FMA when the build machine has them" ON)

add_compile_options(-Wall -Wextra)
if(AGV_AVX2)
  include(CheckCXXSourceRuns)
  check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
                        AGV_CPU_HAS_AVX2)
  if(AGV_CPU_HAS_AVX2)
    add_compile_options(-march=haswell)
  endif()
endif()
if(AGV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)

add_subdirectory(runtime)
if(AGV_BUILD_TRAINER)
  add_subdirectory(trainer)
endif()
if(AGV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
