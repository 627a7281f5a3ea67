# A user's own project built against an installed EMMa: an app on the kernel and a plugin of its own.
cmake_minimum_required(VERSION 3.22)
project(emma_consumer LANGUAGES CXX)
find_package(emma 0.1 REQUIRED)

emma_add_plugin(my_costs SOURCES my_costs.cpp)
add_executable(consumer_app consumer_app.cpp)
target_link_libraries(consumer_app PRIVATE emma::kernel)

# A manifest that uses the installed robot's URDF and this project's plugin folder.
configure_file(manifest.yaml.in ${CMAKE_CURRENT_BINARY_DIR}/manifest.yaml @ONLY)
