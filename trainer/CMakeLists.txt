# The trainer side: one library per folder, from the bottom up; the `agv`
# command on top. Links what the runtime must not: yaml-cpp, OpenCV, CHOLMOD.
#
# The build enforces the layers: a folder's headers ("learn/mlp.hpp") are
# reachable only through its own target. Each target gets an include root in
# the build tree holding one link, to its own folder, so a file can include
# only folders its target links (PUBLIC where its headers need them, PRIVATE
# otherwise): `learn/` cannot include `eval/`, `export/` or `service/`.
find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR suitesparse/cholmod.h REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(OPENBLAS_LIBRARY openblas REQUIRED)

set(AGV_INCLUDE_ROOTS ${CMAKE_CURRENT_BINARY_DIR}/include)

# agv_folder(TARGET FOLDER [SOURCES ...] [PUBLIC ...] [PRIVATE ...]):
# a library of FOLDER's sources (INTERFACE when there are none).
function(agv_folder target folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(root ${AGV_INCLUDE_ROOTS}/${folder})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  if(ARG_SOURCES)
    add_library(${target} ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC ${root})
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
    target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O3>)
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${root})
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC})
  endif()
endfunction()

# Bottom: a dense network as a value; files written whole.
agv_folder(agv_nn nn PUBLIC Eigen3::Eigen)
agv_folder(agv_files files SOURCES files/atomic_file.cpp files/crc32c.cpp files/data_dir.cpp files/small_file.cpp PUBLIC agv_runtime)

# The shipped files, where files::data_dir() finds them: <prefix>/share/agv-tentacle,
# linked into the build tree so that build/bin/agv finds them as an installed one does.
set(AGV_DATA_LAYOUT "models=${PROJECT_SOURCE_DIR}/models" "scenarios=${CMAKE_CURRENT_SOURCE_DIR}/scenarios"
                    "configs=${CMAKE_CURRENT_SOURCE_DIR}/configs")
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/agv-tentacle)
foreach(entry ${AGV_DATA_LAYOUT})
  string(REPLACE "=" ";" pair ${entry})
  list(GET pair 0 name)
  list(GET pair 1 source)
  file(CREATE_LINK ${source} ${PROJECT_BINARY_DIR}/share/agv-tentacle/${name} SYMBOLIC)
  install(DIRECTORY ${source}/ DESTINATION share/agv-tentacle/${name})
endforeach()

# Strict YAML configuration reading (known keys, no duplicates, bounds).
agv_folder(agv_config config SOURCES config/yaml_section.cpp PUBLIC yaml-cpp)

# Maps of real workshops (Nav2 map_server format, read with OpenCV): walls,
# clearance, and the A* route planner on them.
agv_folder(agv_maps maps
  SOURCES maps/occupancy_map.cpp maps/map_world.cpp maps/grid_planner.cpp
  PUBLIC agv_runtime
  PRIVATE agv_config agv_files yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs)

# The workshop simulator.
agv_folder(agv_sim sim
  SOURCES sim/scenario.cpp sim/obstacle_motion.cpp sim/agent_driver.cpp sim/path_smoother.cpp sim/footprint.cpp sim/laser_scanner.cpp sim/environment.cpp
          sim/random_scenario.cpp sim/map_route.cpp
  PUBLIC agv_runtime agv_maps
  PRIVATE agv_config agv_files yaml-cpp ${CHOLMOD_LIBRARY})
target_include_directories(agv_sim PRIVATE ${CHOLMOD_INCLUDE_DIR})

# Recorded laser scans (CARMEN logs, LaserScan CSV) for `agv replay`.
agv_folder(agv_logs logs SOURCES logs/scan_log.cpp PUBLIC agv_runtime PRIVATE agv_files)

# ROS 2 messages over plain DDS (proto/ros2.idl) and the vehicle node on them.
idlc_generate(TARGET agv_ros2_idl FILES ${PROJECT_SOURCE_DIR}/proto/ros2.idl)
agv_folder(agv_ros2 ros2 SOURCES ros2/ros2_topics.cpp ros2/ros2_vehicle.cpp PUBLIC agv_runtime agv_runtime_dds agv_ros2_idl PRIVATE agv_sim)

# Scripted baselines (tentacle rule, APF) behind the simulator's policy interface.
agv_folder(agv_policies policies
  SOURCES policies/scripted_policies.cpp policies/apf_policy.cpp policies/policy_driver.cpp
  PUBLIC agv_runtime agv_sim)

# Episodes, metrics, suites: judging any policy, the runtime's Planner included.
agv_folder(agv_eval eval
  SOURCES eval/episode.cpp eval/evaluation.cpp eval/suites.cpp eval/agent_drivers.cpp
  PUBLIC agv_sim agv_policies agv_runtime
  PRIVATE agv_files Threads::Threads)

# Writing ONNX models (the trainer's export; also used by tests and benchmarks),
# and reading ONNX tensor files (agv onnx run, conformance tests).
agv_folder(agv_export export
  SOURCES export/mlp_onnx.cpp export/actor_export.cpp export/golden_set.cpp export/tensor_file.cpp
  PUBLIC agv_nn agv_runtime
  PRIVATE onnx_proto protobuf::libprotobuf)

# Pictures (OpenCV): scenes, plots, the paper's figures.
agv_folder(agv_viz viz
  SOURCES viz/scene_png.cpp viz/plot_png.cpp viz/training_reward.cpp viz/validation_curves.cpp
  PUBLIC agv_eval opencv_core
  PRIVATE agv_files agv_sim opencv_imgproc opencv_imgcodecs opencv_videoio)

# Learning algorithms only: MLP, Adam, replay, DDPG/TD3, collector, checkpoints.
agv_folder(agv_learn learn
  SOURCES learn/mlp.cpp learn/gemm_avx512.cpp learn/replay_buffer.cpp learn/ddpg.cpp learn/train_config.cpp learn/collector.cpp
          learn/self_play.cpp learn/checkpoint.cpp
  PUBLIC agv_nn agv_sim agv_runtime
  PRIVATE agv_policies agv_config agv_files yaml-cpp Threads::Threads ${OPENBLAS_LIBRARY})

# Experience over DDS from remote workers.
agv_folder(agv_net net
  SOURCES net/experience_link.cpp net/experience_guard.cpp
  PUBLIC agv_learn agv_runtime_dds)

# The training service: loop + rate limiter, run log, export and evaluate.
agv_folder(agv_service service
  SOURCES service/rate_limiter.cpp service/run_log.cpp service/model_export.cpp service/training_service.cpp
  PUBLIC agv_learn agv_net
  PRIVATE agv_eval agv_export agv_files agv_viz Threads::Threads)

# Google Benchmark suites behind `agv bench`.
agv_folder(agv_bench bench
  SOURCES bench/sim_bench.cpp bench/runtime_bench.cpp bench/learner_bench.cpp
  PUBLIC benchmark::benchmark
  PRIVATE agv_eval agv_export agv_files agv_learn agv_alloc_counter)

# The front door.
add_executable(agv
  cli/main.cpp
  cli/scenario_arg.cpp
  cli/json_out.cpp
  cli/errors.cpp
  cli/arg_checks.cpp
  cli/sim_command.cpp
  cli/bench_command.cpp
  cli/onnx_command.cpp
  cli/train_command.cpp
  cli/curves_command.cpp
  cli/eval_command.cpp
  cli/dds_commands.cpp
  cli/fleet_command.cpp
  cli/replay_command.cpp
  cli/drive_command.cpp
  cli/policy_events.cpp
  cli/worker_command.cpp
  cli/figures_command.cpp
)
file(MAKE_DIRECTORY ${AGV_INCLUDE_ROOTS}/cli)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/cli ${AGV_INCLUDE_ROOTS}/cli/cli SYMBOLIC)
target_include_directories(agv PRIVATE ${AGV_INCLUDE_ROOTS}/cli)
target_link_libraries(agv PRIVATE agv_logs agv_ros2 agv_service agv_bench agv_alloc_counter agv_net agv_eval agv_viz agv_export agv_sim agv_runtime_dds agv_runtime
                                  CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(agv PRIVATE agv_config agv_files)
target_compile_options(agv PRIVATE $<$<CONFIG:Release>:-O3>)
install(TARGETS agv RUNTIME DESTINATION bin)
