add_executable(test_nullspace_interpolator test_nullspace_interpolator.cpp test_nullspace_projection.cpp
                                           test_nullspace_elbow_flip.cpp)
target_link_libraries(test_nullspace_interpolator PRIVATE emma_kernel emma_warnings GTest::gtest_main)
# The header-only kinematics of the plugin (J_g^b, Eq. 18-21), checked here by finite differences.
target_include_directories(test_nullspace_interpolator PRIVATE ${PROJECT_SOURCE_DIR}/plugins/nullspace_interpolator)
target_compile_definitions(test_nullspace_interpolator PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_nullspace_interpolator nullspace_interpolator ur_ik dls_ik tube_envelope esdf emma_costs lm_sparse)
gtest_discover_tests(test_nullspace_interpolator DISCOVERY_TIMEOUT 60)
