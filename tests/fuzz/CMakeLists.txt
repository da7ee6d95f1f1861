# Fuzz target (preset fuzz: clang, libFuzzer, ASan + UBSan). Run it with tests/fuzz/run.sh.
add_executable(config_fuzz config_fuzz.cpp)
target_link_libraries(config_fuzz PRIVATE selfright_experiment selfright_options)
target_compile_options(config_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(config_fuzz PRIVATE -fsanitize=fuzzer)
