emma_add_plugin(emma_costs SOURCES emma_costs.cpp manipulability.cpp obstacles.cpp smoothness.cpp workspace.cpp)
target_include_directories(emma_costs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
emma_install_plugin(emma_costs)
