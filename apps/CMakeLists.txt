find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)

add_executable(emma emma/main.cpp emma/cmd_info.cpp emma/cmd_fk.cpp emma/cmd_ik.cpp emma/cmd_world.cpp emma/cmd_plan.cpp emma/cmd_run.cpp emma/json_output.cpp emma/png.cpp)
target_link_libraries(emma PRIVATE emma_kernel emma_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS emma RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(EMMA_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
