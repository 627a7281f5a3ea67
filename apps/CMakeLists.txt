find_package(CLI11 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
# Figures (run and evaluation plots, field slices) drawn with Cairo and written as PNG, SVG or PDF: a library
# of its own so the tests can draw without the CLI.
add_library(emma_plot STATIC emma/figure_format.cpp emma/rect_clip.cpp emma/surface.cpp emma/plot_axes.cpp
                             emma/plot_legend.cpp emma/plot_marks.cpp emma/plot_charts.cpp emma/plot_3d.cpp)
target_include_directories(emma_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/emma)
target_link_libraries(emma_plot PUBLIC emma_kernel PRIVATE emma_warnings PkgConfig::CAIRO PkgConfig::FONTCONFIG)

add_executable(emma emma/main.cpp emma/cmd_info.cpp emma/cmd_fk.cpp emma/cmd_ik.cpp emma/cmd_world.cpp emma/cmd_plan.cpp emma/cmd_run.cpp emma/cmd_eval.cpp emma/eval_tables.cpp emma/reproduction.cpp emma/set_option.cpp emma/cli_checks.cpp emma/run_outputs.cpp emma/figures.cpp emma/json_output.cpp)
target_link_libraries(emma PRIVATE emma_kernel emma_plot emma_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
# `emma eval --suite NAME` finds the shipped suites here when NAME is not a file.
target_compile_definitions(emma PRIVATE EMMA_SUITES_DIR="${PROJECT_SOURCE_DIR}/scenarios/suites")
install(TARGETS emma RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(EMMA_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
