find_package(nlohmann_json 3 REQUIRED CONFIG)
# The figure tests parse the SVGs with expat (figure_files.hpp).
pkg_check_modules(EXPAT REQUIRED IMPORTED_TARGET expat)
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE emma_kernel emma_warnings GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EMMA_BINARY="$<TARGET_FILE:emma>")
add_dependencies(test_cli emma esdf ur_ik dls_ik tube_envelope emma_costs lm_sparse nlopt_solver nullspace_interpolator redyn_controller
                 gp_controller f3b_controller tracked_plant base_mpc)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60)

# plan, run and eval through the CLI.
add_executable(test_cli_pipeline test_cli_pipeline.cpp)
target_link_libraries(test_cli_pipeline PRIVATE emma_kernel emma_warnings GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_pipeline PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EMMA_BINARY="$<TARGET_FILE:emma>")
add_dependencies(test_cli_pipeline test_cli)  # the plugins test_cli waits for
gtest_discover_tests(test_cli_pipeline DISCOVERY_TIMEOUT 60)

# Hostile inputs: refused up front with the option or file, line and field named.
add_executable(test_cli_inputs test_cli_inputs.cpp)
target_link_libraries(test_cli_inputs PRIVATE emma_warnings GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_inputs PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EMMA_BINARY="$<TARGET_FILE:emma>")
add_dependencies(test_cli_inputs test_cli)  # the plugins test_cli waits for
gtest_discover_tests(test_cli_inputs DISCOVERY_TIMEOUT 60)

# `--plant`: the MuJoCo plant through the CLI.
if(TARGET mujoco_plant)
  add_executable(test_cli_plant test_cli_plant.cpp)
  target_link_libraries(test_cli_plant PRIVATE emma_warnings GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(test_cli_plant PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EMMA_BINARY="$<TARGET_FILE:emma>")
  add_dependencies(test_cli_plant test_cli mujoco_plant)
  gtest_discover_tests(test_cli_plant DISCOVERY_TIMEOUT 60)
endif()

# The figures `emma run` and `emma eval` write, in each --format.
add_executable(test_cli_figures test_cli_figures.cpp)
target_link_libraries(test_cli_figures PRIVATE emma_warnings GTest::gtest_main PkgConfig::EXPAT)
target_compile_definitions(test_cli_figures PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EMMA_BINARY="$<TARGET_FILE:emma>")
add_dependencies(test_cli_figures test_cli)  # the plugins test_cli waits for
gtest_discover_tests(test_cli_figures DISCOVERY_TIMEOUT 60)

# The figures and their drawing surface, without the CLI.
add_executable(test_plot test_plot.cpp test_surface.cpp)
target_link_libraries(test_plot PRIVATE emma_plot emma_warnings GTest::gtest_main PkgConfig::EXPAT)
gtest_discover_tests(test_plot DISCOVERY_TIMEOUT 60)

# Every shipped robot x every shipped scenario through `emma run`, one ctest test per pair (listed when ctest
# runs, so a new robot or scenario is covered without a rebuild). Not under sanitizers: the matrix runs the
# code test_cli runs there, on more data, and at -O1 with ASan its ~40 CPU-seconds grew out of CI's budget.
if(NOT EMMA_SANITIZE)
  add_executable(test_robots test_robots.cpp)
  target_link_libraries(test_robots PRIVATE emma_kernel emma_warnings GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(test_robots PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EMMA_BINARY="$<TARGET_FILE:emma>")
  add_dependencies(test_robots test_cli)  # the plugins test_cli waits for
  gtest_discover_tests(test_robots DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()

# `emma eval --shard`, `--merge` and `--jobs`: the same reports as one unsharded, single-threaded run.
add_executable(test_cli_shards test_cli_shards.cpp)
target_link_libraries(test_cli_shards PRIVATE emma_warnings GTest::gtest_main)
target_compile_definitions(test_cli_shards PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EMMA_BINARY="$<TARGET_FILE:emma>")
add_dependencies(test_cli_shards test_cli)  # the plugins test_cli waits for
gtest_discover_tests(test_cli_shards DISCOVERY_TIMEOUT 60)

# `emma view`: the page's bytes and errors, and headless Chromium drawing it. Skipped, saying why, where
# chromium is missing or emma was built without its page (no web/node_modules: apps/CMakeLists.txt).
add_executable(test_view test_view.cpp)
target_link_libraries(test_view PRIVATE emma_warnings GTest::gtest_main PkgConfig::CAIRO)
target_compile_definitions(test_view PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EMMA_BINARY="$<TARGET_FILE:emma>")
add_dependencies(test_view test_cli)  # the plugins test_cli waits for
gtest_discover_tests(test_view DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 90)

# The random-worlds campaign (apps/random_worlds): its parts, and a 50-scenario slice of the campaign through
# the planner (the full 1,000: docs/random_worlds.md).
add_executable(test_random_worlds test_random_worlds.cpp)
target_link_libraries(test_random_worlds PRIVATE emma_random_worlds emma_warnings GTest::gtest_main)
target_compile_definitions(test_random_worlds PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_random_worlds DISCOVERY_TIMEOUT 60)
if(NOT EMMA_SANITIZE)
  add_test(NAME random_worlds_slice
           COMMAND random_worlds --count 50 --jobs 2 -o ${CMAKE_CURRENT_BINARY_DIR}/random_worlds_slice)
endif()

# Memory: the world's estimate per cell against a command's peak, the budget, an allocation failure's blame.
# Not under sanitizers: their shadow memory is in every peak and an address-space limit stops them.
if(NOT EMMA_SANITIZE)
  add_executable(test_cli_limits test_cli_limits.cpp)
  target_link_libraries(test_cli_limits PRIVATE emma_kernel emma_warnings GTest::gtest_main)
  target_compile_definitions(test_cli_limits PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EMMA_BINARY="$<TARGET_FILE:emma>")
  add_dependencies(test_cli_limits test_cli)  # the plugins test_cli waits for
  gtest_discover_tests(test_cli_limits DISCOVERY_TIMEOUT 60)
endif()

# Every plugin README's parameter table against the schema `emma info` prints.
add_executable(test_plugin_readmes test_plugin_readmes.cpp)
target_link_libraries(test_plugin_readmes PRIVATE emma_warnings GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_plugin_readmes PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EMMA_BINARY="$<TARGET_FILE:emma>")
add_dependencies(test_plugin_readmes test_cli)  # the plugins test_cli waits for
gtest_discover_tests(test_plugin_readmes DISCOVERY_TIMEOUT 60)
