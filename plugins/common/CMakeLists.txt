# emma_plugin_common: header-only helpers the in-tree plugins share (the plants' track drive, servos, sensors,
# cleat vibration, seeded noise and Plant plumbing; the baselines' whole-body kinematics; when a
# receding-horizon controller re-solves). Built on the SDK only.
add_library(emma_plugin_common INTERFACE)
target_include_directories(emma_plugin_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(emma_plugin_common INTERFACE emma_sdk)
