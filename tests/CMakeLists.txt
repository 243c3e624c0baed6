find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)

add_executable(agv_runtime_tests
  runtime/geometry_test.cpp
  runtime/tentacles_test.cpp
  runtime/zones_test.cpp
  runtime/global_path_test.cpp
  runtime/segment_grid_test.cpp
  runtime/state_test.cpp
  runtime/action_test.cpp
  runtime/rear_memory_test.cpp
  runtime/give_way_test.cpp
  runtime/cpu_isa_test.cpp
)
target_link_libraries(agv_runtime_tests PRIVATE agv_runtime agv_alloc_counter GTest::gtest_main)
# cpu_isa_test.cpp tests the runtime's internal ISA cap (runtime/src/cpu_isa.hpp).
target_include_directories(agv_runtime_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
gtest_discover_tests(agv_runtime_tests)

if(AGV_BUILD_TRAINER)
  # The engine on exported and on broken models (uses the trainer's exporter).
  add_executable(agv_onnx_tests
    onnx/conformance_test.cpp
    onnx/model_test.cpp
    onnx/self_test_test.cpp
    runtime/planner_test.cpp
  )
  target_link_libraries(agv_onnx_tests PRIVATE agv_runtime agv_export agv_files agv_alloc_counter onnx_proto GTest::gtest_main
                                               Threads::Threads)
  gtest_discover_tests(agv_onnx_tests)

  # ctest runs tests side by side, and two DDS tests on one domain hear each
  # other (a push of one reaching the other's vehicle failed a CI run). So each
  # picks its domain from its own range: agv_dds_tests 1-100, agv_ros2_tests
  # 101-110, hot_push_test.sh 111-130, remote_workers_test.sh 131-150,
  # dds_security_test.sh 151-170, the hostile push test 171-199.
  add_executable(agv_dds_tests dds/dds_test.cpp dds/experience_guard_test.cpp)
  target_link_libraries(agv_dds_tests PRIVATE agv_runtime_dds agv_export agv_net onnx_proto GTest::gtest_main)
  target_compile_definitions(agv_dds_tests PRIVATE AGV_PROTO_DIR="${PROJECT_SOURCE_DIR}/proto")
  gtest_discover_tests(agv_dds_tests PROPERTIES TIMEOUT 60)

  add_executable(agv_ros2_tests dds/ros2_drive_test.cpp)
  target_link_libraries(agv_ros2_tests PRIVATE agv_ros2 agv_sim GTest::gtest_main)
  target_compile_definitions(agv_ros2_tests PRIVATE AGV_PROTO_DIR="${PROJECT_SOURCE_DIR}/proto" AGV_BIN="$<TARGET_FILE:agv>")
  add_dependencies(agv_ros2_tests agv)
  gtest_discover_tests(agv_ros2_tests PROPERTIES TIMEOUT 90)

  add_test(NAME dds.trainer_hot_pushes_to_a_running_vehicle
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/hot_push_test.sh $<TARGET_FILE:agv> ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:make_test_actor>)
  set_tests_properties(dds.trainer_hot_pushes_to_a_running_vehicle PROPERTIES TIMEOUT 120)

  add_test(NAME dds.training_from_two_remote_workers
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/remote_workers_test.sh $<TARGET_FILE:agv> ${PROJECT_SOURCE_DIR})
  set_tests_properties(dds.training_from_two_remote_workers PROPERTIES TIMEOUT 120)

  add_test(NAME dds.security_keeps_unauthenticated_participants_out
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/dds_security_test.sh $<TARGET_FILE:agv> ${PROJECT_SOURCE_DIR})
  set_tests_properties(dds.security_keeps_unauthenticated_participants_out PROPERTIES TIMEOUT 120)

  add_executable(make_test_actor tools/make_test_actor.cpp)
  target_link_libraries(make_test_actor PRIVATE agv_export agv_files)
  # Vehicle software's view: install, find_package(agv_runtime), build the
  # example. (Not in the sanitizer build: the example is built without them.)
  if(NOT AGV_SANITIZE)
    add_test(NAME runtime.example_builds_against_installed_package
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/install_example_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                     $<TARGET_FILE:make_test_actor>)
  endif()
endif()

if(AGV_BUILD_TRAINER)
  add_executable(agv_sim_tests
    sim/scenario_test.cpp
    sim/obstacle_motion_test.cpp
    sim/path_smoother_test.cpp
    sim/kinematics_test.cpp
    sim/laser_scanner_test.cpp
    sim/scan_resampler_test.cpp
    sim/environment_test.cpp
    sim/random_scenario_test.cpp
  )
  target_link_libraries(agv_sim_tests PRIVATE agv_sim agv_policies agv_eval GTest::gtest_main)
  target_compile_definitions(agv_sim_tests PRIVATE AGV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/trainer/scenarios")
  gtest_discover_tests(agv_sim_tests)

  # Maps: files drawn by the tests with OpenCV, and ../shared's public maps when present.
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
  add_executable(agv_map_tests maps/map_test.cpp)
  target_link_libraries(agv_map_tests PRIVATE agv_maps agv_sim agv_policies agv_eval agv_learn opencv_core opencv_imgproc opencv_imgcodecs
                                              GTest::gtest_main)
  target_compile_definitions(agv_map_tests PRIVATE AGV_TEST_SRC="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(agv_map_tests)

  add_executable(agv_viz_tests viz/plot_test.cpp)
  target_link_libraries(agv_viz_tests PRIVATE agv_viz GTest::gtest_main)
  gtest_discover_tests(agv_viz_tests)

  add_executable(agv_learn_tests
    learn/mlp_test.cpp
    learn/gemm_avx512_test.cpp
    learn/replay_buffer_test.cpp
    learn/checkpoint_test.cpp
    learn/self_play_test.cpp
    learn/collector_test.cpp
    learn/train_config_test.cpp
    service/training_service_test.cpp
    eval/evaluation_test.cpp
    eval/agents_test.cpp
  )
  target_link_libraries(agv_learn_tests PRIVATE agv_service agv_learn agv_eval agv_export GTest::gtest_main)
  target_compile_definitions(agv_learn_tests PRIVATE AGV_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}" AGV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(agv_learn_tests)

  # The command line, as users call it: runs the real `agv` binary.
  find_package(nlohmann_json REQUIRED)
  # The hostile-input suite: bad configs, scenarios, checkpoints, keys and
  # arguments, each with its exit code and message.
  foreach(suite agv_cli_tests:cli/agv_cli_test.cpp agv_hostile_tests:cli/hostile_input_test.cpp)
    string(REPLACE ":" ";" pair ${suite})
    list(GET pair 0 name)
    list(GET pair 1 source)
    add_executable(${name} ${source} cli/run_agv.cpp)
    target_link_libraries(${name} PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
    target_compile_definitions(${name} PRIVATE AGV_BIN="$<TARGET_FILE:agv>"
                               AGV_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}" AGV_TEST_SRC="${CMAKE_CURRENT_SOURCE_DIR}")
    add_dependencies(${name} agv)
    gtest_discover_tests(${name} PROPERTIES TIMEOUT 120)
  endforeach()
endif()
