# emma::kernel: the pipeline on top of the SDK (manifests, loader, scenarios, planner, execution, metrics,
# suites, collision validator), for apps and tests; plugins never link it.
find_package(Threads REQUIRED)
find_package(TBB REQUIRED CONFIG)
add_library(emma_kernel SHARED
  src/collision_validator.cpp
  src/collision_world.cpp
  src/execution.cpp
  src/execution_channels.cpp
  src/execution_fault_log.cpp
  src/execution_measurement.cpp
  src/execution_servo_watch.cpp
  src/execution_faults.cpp
  src/execution_references.cpp
  src/execution_replan.cpp
  src/remaining_path.cpp
  src/manifest.cpp
  src/metrics.cpp
  src/paper_values.cpp
  src/parameters.cpp
  src/path_problem.cpp
  src/planner.cpp
  src/holistic_avoidance.cpp
  src/path_timing.cpp
  src/plan_checks.cpp
  src/plugin_loader.cpp
  src/run_collisions.cpp
  src/robot.cpp
  src/run_limits.cpp
  src/scenario.cpp
  src/scenario_faults.cpp
  src/suite.cpp
  src/world_parser.cpp
  src/yaml_reader.cpp)
add_library(emma::kernel ALIAS emma_kernel)
# Installed apart from the SDK's headers, so a plugin built against an installed copy cannot see them either.
target_include_directories(emma_kernel PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/emma_pipeline>)
target_link_libraries(emma_kernel
  PUBLIC emma_sdk
  PRIVATE emma_warnings yaml-cpp urdfdom::urdfdom_model octomap fcl TBB::tbb Threads::Threads ${CMAKE_DL_LIBS})
set_target_properties(emma_kernel PROPERTIES OUTPUT_NAME emma_kernel EXPORT_NAME kernel
                                             VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
install(TARGETS emma_kernel EXPORT emmaTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/emma DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/emma_pipeline)
