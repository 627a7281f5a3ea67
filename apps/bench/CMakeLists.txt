find_package(benchmark REQUIRED CONFIG)
find_package(orocos_kdl CONFIG QUIET)

# emma_add_benchmark(<name> <source>): a Google Benchmark binary; KDL (liborocos-kdl-dev, benchmark-only) is
# linked when present, as the reference the ratios are taken against.
function(emma_add_benchmark name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE emma_kernel emma_warnings benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE EMMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(orocos_kdl_FOUND)
    target_compile_definitions(${name} PRIVATE EMMA_WITH_KDL=1)
    target_include_directories(${name} SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
    target_link_libraries(${name} PRIVATE ${orocos_kdl_LIBRARIES})
  endif()
endfunction()

emma_add_benchmark(bench_robot_model bench_robot_model.cpp)
emma_add_benchmark(bench_ik bench_ik.cpp)
add_dependencies(bench_ik ur_ik dls_ik tube_envelope)
find_package(dynamicEDT3D CONFIG REQUIRED)
emma_add_benchmark(bench_world bench_world.cpp)
target_link_libraries(bench_world PRIVATE octomap dynamicedt3d)
add_dependencies(bench_world esdf)
