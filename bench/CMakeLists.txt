# Benchmarks (Google Benchmark) and the table of BENCHMARKS.md (selfright_bench --table).
add_executable(selfright_bench selfright_bench.cpp)
target_link_libraries(selfright_bench PRIVATE selfright_app benchmark::benchmark selfright_warnings selfright_options)
