# The trainer side: simulator, scripted policies, evaluation, pictures and the
# `agv` command. Links what the runtime must not: yaml-cpp, OpenCV, CHOLMOD.
find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(benchmark REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR suitesparse/cholmod.h REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

add_library(agv_sim
  sim/scenario.cpp
  sim/path_smoother.cpp
  sim/footprint.cpp
  sim/laser_scanner.cpp
  sim/environment.cpp
  sim/random_scenario.cpp
  policies/scripted_policies.cpp
  policies/apf_policy.cpp
  eval/episode.cpp
)
target_include_directories(agv_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(agv_sim PUBLIC agv_runtime yaml-cpp ${CHOLMOD_LIBRARY})
target_compile_options(agv_sim PRIVATE $<$<CONFIG:Release>:-O3>)

# Writing ONNX models (the trainer's export; also used by tests and benchmarks).
add_library(agv_export export/mlp_onnx.cpp export/actor_export.cpp)
target_include_directories(agv_export PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agv_export PUBLIC agv_runtime Eigen3::Eigen PRIVATE onnx_proto protobuf::libprotobuf)

add_library(agv_viz viz/scene_png.cpp viz/plot_png.cpp)
target_include_directories(agv_viz PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(agv_viz PUBLIC agv_sim opencv_core opencv_imgproc opencv_imgcodecs)

# Learning: MLPs, Adam, replay, DDPG/TD3, the training service, evaluation.
find_package(Threads REQUIRED)
add_library(agv_learn
  learn/mlp.cpp
  learn/replay_buffer.cpp
  learn/ddpg.cpp
  learn/train_config.cpp
  learn/collector.cpp
  learn/checkpoint.cpp
  learn/trainer.cpp
  net/experience_link.cpp
  eval/evaluation.cpp
  eval/suites.cpp
)
target_include_directories(agv_learn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(agv_learn PRIVATE AGV_DEFAULT_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")
find_library(OPENBLAS_LIBRARY openblas REQUIRED)
target_link_libraries(agv_learn PUBLIC agv_sim agv_export agv_viz agv_runtime_dds Threads::Threads PRIVATE ${OPENBLAS_LIBRARY})
target_compile_options(agv_learn PRIVATE $<$<CONFIG:Release>:-O3>)

add_executable(agv
  cli/main.cpp
  cli/scenario_arg.cpp
  cli/json_out.cpp
  cli/sim_command.cpp
  cli/bench_command.cpp
  cli/onnx_command.cpp
  cli/train_command.cpp
  cli/eval_command.cpp
  cli/dds_commands.cpp
  cli/worker_command.cpp
  cli/figures_command.cpp
  bench/sim_bench.cpp
  bench/runtime_bench.cpp
  bench/learner_bench.cpp
  bench/alloc_counter.cpp
)
target_compile_definitions(agv PRIVATE AGV_DEFAULT_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios"
                                       AGV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(agv PRIVATE agv_runtime_dds agv_learn agv_sim agv_viz agv_export CLI11::CLI11 nlohmann_json::nlohmann_json benchmark::benchmark)
target_compile_options(agv PRIVATE $<$<CONFIG:Release>:-O3>)
