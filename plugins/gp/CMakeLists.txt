emma_add_plugin(gp_controller SOURCES gp_controller.cpp)
target_include_directories(gp_controller PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
emma_install_plugin(gp_controller)
