# agv_runtime: what vehicle software links. Eigen and ONNX protobuf only; no
# OpenCV, YAML or DDS here.
add_library(agv_runtime
  src/status.cpp
  src/config_check.cpp
  src/cpu_isa.cpp
  src/geometry.cpp
  src/tentacles.cpp
  src/zones.cpp
  src/segment_grid.cpp
  src/global_path.cpp
  src/state_spec.cpp
  src/lane_returns.cpp
  src/recovery.cpp
  src/rear_memory.cpp
  src/back_up.cpp
  src/state_builder.cpp
  src/movers.cpp
  src/give_way.cpp
  src/scan_resampler.cpp
  src/action.cpp
  src/model_error.cpp
  src/onnx_model.cpp
  src/onnx_session.cpp
  src/onnx_engine/graph_builder.cpp
  src/onnx_engine/matvec.cpp
  src/onnx_engine/ops/activation.cpp
  src/onnx_engine/ops/gemm.cpp
  src/onnx_engine/ops/matmul.cpp
  src/onnx_engine/ops/add.cpp
  src/onnx_engine/ops/clip.cpp
  src/onnx_engine/ops/constant.cpp
  src/onnx_engine/ops/flatten.cpp
  src/onnx_engine/ops/concat.cpp
  src/onnx_engine/ops/transpose.cpp
  src/model_contract.cpp
  src/model_self_test.cpp
  src/safety_shield.cpp
  src/planner.cpp
)
add_library(agv::runtime ALIAS agv_runtime)
target_include_directories(agv_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(agv_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(agv_runtime PUBLIC Eigen3::Eigen PRIVATE onnx_proto protobuf::libprotobuf)
# Lets tests forbid Eigen heap allocation around real-time calls
# (Eigen::internal::set_is_malloc_allowed); the check costs nothing otherwise.
target_compile_definitions(agv_runtime PUBLIC EIGEN_RUNTIME_NO_MALLOC)
# -fopenmp-simd: honour `#pragma omp simd` in the hot loops (no OpenMP runtime).
# -fno-trapping-math: nothing here installs floating-point trap handlers, and
# without it GCC will not if-convert the branch-free selects in those loops.
# Neither flag changes a computed value.
target_compile_options(agv_runtime PRIVATE -fopenmp-simd -fno-trapping-math -fno-math-errno $<$<CONFIG:Release>:-O3>)

find_package(Threads REQUIRED)
add_subdirectory(dds)

# Installed and exported as a CMake package: find_package(agv_runtime), target agv::runtime.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(agv_runtime PROPERTIES EXPORT_NAME runtime)
install(TARGETS agv_runtime EXPORT agv_runtimeTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/agv DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT agv_runtimeTargets NAMESPACE agv:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/agv_runtime)
configure_package_config_file(cmake/agv_runtimeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/agv_runtimeConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/agv_runtime)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/agv_runtimeConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/agv_runtimeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/agv_runtimeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/agv_runtime)

# Tests and benchmarks only (never installed): counts operator new calls.
# An object library, so its operator new replaces the global one in every
# program that links it.
add_library(agv_alloc_counter OBJECT testing/alloc_counter.cpp)
target_include_directories(agv_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
