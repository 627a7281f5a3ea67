add_executable(test_base_mpc test_base_mpc.cpp test_base_mpc_sensors.cpp test_base_mpc_slip.cpp test_chain_qp.cpp
                             test_slip_estimator.cpp
                             ${PROJECT_SOURCE_DIR}/plugins/base_mpc/slip_estimator.cpp)
target_link_libraries(test_base_mpc PRIVATE emma_kernel emma_testing emma_warnings GTest::gtest_main)
target_compile_definitions(test_base_mpc PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(test_base_mpc PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                                                 ${PROJECT_SOURCE_DIR}/plugins/base_mpc)
add_dependencies(test_base_mpc base_mpc)
gtest_discover_tests(test_base_mpc DISCOVERY_TIMEOUT 60)
