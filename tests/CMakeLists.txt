find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(agv_runtime_tests
  runtime/geometry_test.cpp
  runtime/tentacles_test.cpp
  runtime/zones_test.cpp
  runtime/global_path_test.cpp
  runtime/state_test.cpp
  runtime/action_test.cpp
)
target_link_libraries(agv_runtime_tests PRIVATE agv_runtime GTest::gtest_main)
gtest_discover_tests(agv_runtime_tests)

if(AGV_BUILD_TRAINER)
  add_executable(agv_sim_tests
    sim/scenario_test.cpp
    sim/path_smoother_test.cpp
    sim/kinematics_test.cpp
    sim/laser_scanner_test.cpp
    sim/environment_test.cpp
    sim/random_scenario_test.cpp
  )
  target_link_libraries(agv_sim_tests PRIVATE agv_sim GTest::gtest_main)
  target_compile_definitions(agv_sim_tests PRIVATE AGV_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/trainer/scenarios")
  gtest_discover_tests(agv_sim_tests)

  # The command line, as users call it.
  add_test(NAME cli.sim_straight_collides
    COMMAND ${CMAKE_COMMAND} -DAGV=$<TARGET_FILE:agv> -DOUT=${CMAKE_CURRENT_BINARY_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/sim_cli_test.cmake)
endif()
