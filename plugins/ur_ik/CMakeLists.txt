emma_add_plugin(ur_ik SOURCES ur_ik.cpp ur_kinematics.cpp)
target_include_directories(ur_ik PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
emma_install_plugin(ur_ik)
