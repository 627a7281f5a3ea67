# emma::sdk: everything a plugin may use (the interfaces, the robot model, the world, the reference cursor, the
# log, the errors and files helpers, math/). Plugins link this library only, so a plugin that includes a
# pipeline header (planner, execution, loader, ...) does not build.
find_package(Threads REQUIRED)
find_package(TBB REQUIRED CONFIG)
add_library(emma_sdk SHARED
  src/errors.cpp
  src/files.cpp
  src/log.cpp
  src/math/parallel.cpp
  src/reference.cpp
  src/robot_model.cpp
  src/urdf_reader.cpp
  src/urdf_joint_tree.cpp
  src/world.cpp)
add_library(emma::sdk ALIAS emma_sdk)
target_include_directories(emma_sdk PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(emma_sdk
  PUBLIC emma_interfaces spdlog::spdlog
  PRIVATE emma_warnings urdfdom::urdfdom_model octomap TBB::tbb Threads::Threads)
set_target_properties(emma_sdk PROPERTIES OUTPUT_NAME emma_sdk EXPORT_NAME sdk
                                          VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
install(TARGETS emma_sdk EXPORT emmaTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/emma DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
