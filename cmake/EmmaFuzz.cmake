# EMMA_FUZZ: libFuzzer needs clang; the kernel is instrumented for coverage (fuzzer-no-link) and ASan+UBSan
# so a parser bug is found where it happens; only the fuzz targets link libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "EMMA_FUZZ needs clang++ (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
endif()
if(EMMA_SANITIZE)
  message(FATAL_ERROR "EMMA_FUZZ brings its own sanitizers; leave EMMA_SANITIZE off")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                    -fno-sanitize-recover=all)
add_link_options(-fsanitize=address,undefined)
