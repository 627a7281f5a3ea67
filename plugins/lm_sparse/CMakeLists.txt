emma_add_plugin(lm_sparse SOURCES lm_sparse.cpp)
emma_install_plugin(lm_sparse)
