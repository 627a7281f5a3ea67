# Header-only contracts: Eigen and the standard library only.
add_library(emma_interfaces INTERFACE)
add_library(emma::interfaces ALIAS emma_interfaces)
target_include_directories(emma_interfaces INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(emma_interfaces INTERFACE Eigen3::Eigen)
target_compile_features(emma_interfaces INTERFACE cxx_std_17)
set_target_properties(emma_interfaces PROPERTIES EXPORT_NAME interfaces)
install(TARGETS emma_interfaces EXPORT emmaTargets)
install(DIRECTORY emma DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
