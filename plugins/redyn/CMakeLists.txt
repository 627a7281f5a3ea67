emma_add_plugin(redyn_controller SOURCES redyn_controller.cpp)
target_include_directories(redyn_controller PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
emma_install_plugin(redyn_controller)
