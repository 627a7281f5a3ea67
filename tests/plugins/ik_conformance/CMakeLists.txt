# The conformance suite every IkSolver plugin must pass; one YAML in cases/ per plugin and robot.
add_executable(test_ik_conformance test_ik_conformance.cpp)
target_link_libraries(test_ik_conformance PRIVATE emma_kernel emma_warnings GTest::gtest_main yaml-cpp)
target_compile_definitions(test_ik_conformance PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                       EMMA_CASES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/cases")
add_dependencies(test_ik_conformance ur_ik dls_ik)
gtest_discover_tests(test_ik_conformance DISCOVERY_TIMEOUT 60)
