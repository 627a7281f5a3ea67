find_package(nlohmann_json 3 REQUIRED CONFIG)
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE emma_kernel emma_warnings GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EMMA_BINARY="$<TARGET_FILE:emma>")
add_dependencies(test_cli emma esdf ur_ik dls_ik tube_envelope emma_costs lm_sparse nlopt_solver nullspace_interpolator
                 f3b_controller tracked_plant base_mpc)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60)
