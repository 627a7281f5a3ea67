emma_add_plugin(dls_ik SOURCES dls_ik.cpp)
emma_install_plugin(dls_ik)
