emma_add_plugin(tracked_plant SOURCES tracked_plant.cpp)
target_include_directories(tracked_plant PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
emma_install_plugin(tracked_plant)
