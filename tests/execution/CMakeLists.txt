# The closed loop on the real plugins: plant, base MPC and F3B together; test_replan_loop: replanning in it,
# the stall scenarios to their end, and the run's length limit.
# A controller that throws out of its tick, built only for the tests (tests/execution/test_faults.cpp).
set(EMMA_TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
emma_add_plugin(throwing_controller SOURCES throwing_controller.cpp)
set_target_properties(throwing_controller PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${EMMA_TEST_PLUGIN_DIR})

foreach(test test_execution test_replan_loop)
  add_executable(${test} ${test}.cpp)
  target_link_libraries(${test} PRIVATE emma_kernel emma_warnings GTest::gtest_main)
  target_compile_definitions(${test} PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${test} PRIVATE ${PROJECT_SOURCE_DIR}/apps/bench)
  add_dependencies(${test} ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver
                   nullspace_interpolator f3b_controller tracked_plant base_mpc)
  gtest_discover_tests(${test} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endforeach()
# test_execution also holds the every-tick collision verdict, the faults (through `emma run` too) and the
# servo watch and where a replan continues (their sources compiled in: the kernel exports only its API).
find_package(nlohmann_json 3 REQUIRED CONFIG)
target_sources(test_execution PRIVATE test_run_collisions.cpp test_faults.cpp test_fault_parsing.cpp
                                      test_servo_watch.cpp ${PROJECT_SOURCE_DIR}/kernel/src/execution_servo_watch.cpp
                                      test_remaining_path.cpp ${PROJECT_SOURCE_DIR}/kernel/src/remaining_path.cpp)
target_link_libraries(test_execution PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_execution PRIVATE EMMA_TEST_PLUGIN_DIR="${EMMA_TEST_PLUGIN_DIR}"
                                                  EMMA_BINARY="$<TARGET_FILE:emma>")
target_include_directories(test_execution PRIVATE ${PROJECT_SOURCE_DIR}/kernel/src)
add_dependencies(test_execution throwing_controller emma)
