find_package(Threads REQUIRED)
emma_add_plugin(esdf SOURCES esdf.cpp edt.cpp LIBRARIES Threads::Threads)
target_include_directories(esdf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
emma_install_plugin(esdf)
# sqrt without the errno branch (nothing here reads errno): the field's build takes a square root per cell.
target_compile_options(esdf PRIVATE -fno-math-errno)
