emma_add_plugin(base_mpc SOURCES base_mpc.cpp)
emma_install_plugin(base_mpc)
