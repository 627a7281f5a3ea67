# libFuzzer targets (EMMA_FUZZ builds, clang++): one per parser users feed. run_fuzzers.sh builds and runs
# them; seed_corpus.sh gives each its seeds from the repository's robots, scenarios and test data.
add_library(emma_fuzz_input STATIC fuzz_input.cpp)
target_link_libraries(emma_fuzz_input PUBLIC emma_kernel PRIVATE emma_warnings)
target_compile_definitions(emma_fuzz_input PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

set(EMMA_FUZZ_TARGETS fuzz_manifest fuzz_scenario fuzz_suite fuzz_urdf fuzz_poses_csv fuzz_octomap)
foreach(target IN LISTS EMMA_FUZZ_TARGETS)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE emma_fuzz_input emma_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The CSV reader is the CLI's; compiled in here rather than linking the whole CLI.
target_sources(fuzz_poses_csv PRIVATE ${PROJECT_SOURCE_DIR}/apps/emma/poses_csv.cpp)
target_include_directories(fuzz_poses_csv PRIVATE ${PROJECT_SOURCE_DIR}/apps/emma)

add_executable(make_octomap_seeds make_octomap_seeds.cpp)
target_link_libraries(make_octomap_seeds PRIVATE emma_kernel emma_warnings)
