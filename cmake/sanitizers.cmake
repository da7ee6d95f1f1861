# AddressSanitizer + UndefinedBehaviorSanitizer for the dev preset; linked into every target.
if(SELFRIGHT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The fuzz preset (clang): every object instrumented for libFuzzer's coverage feedback; the
# fuzz targets themselves link -fsanitize=fuzzer (tests/fuzz/CMakeLists.txt).
if(SELFRIGHT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SELFRIGHT_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
