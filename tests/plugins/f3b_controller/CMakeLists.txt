add_executable(test_f3b_controller test_f3b_controller.cpp)
target_link_libraries(test_f3b_controller PRIVATE emma_kernel emma_warnings GTest::gtest_main)
target_include_directories(test_f3b_controller PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_f3b_controller PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_f3b_controller ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse nlopt_solver
                 nullspace_interpolator f3b_controller)
gtest_discover_tests(test_f3b_controller DISCOVERY_TIMEOUT 60)
