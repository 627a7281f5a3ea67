add_executable(test_tracked_plant test_tracked_plant.cpp test_tracked_plant_ground.cpp
                                  test_tracked_plant_arm_sensors.cpp)
target_link_libraries(test_tracked_plant PRIVATE emma_kernel emma_testing emma_warnings GTest::gtest_main)
target_include_directories(test_tracked_plant PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_tracked_plant PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      EMMA_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
# Most tests load the plant alone; TheFullRobotManifestsLoadIt loads every plugin of the robot manifests.
add_dependencies(test_tracked_plant tracked_plant ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver
                 nullspace_interpolator f3b_controller)
gtest_discover_tests(test_tracked_plant DISCOVERY_TIMEOUT 60)
