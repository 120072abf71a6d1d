# Controller step time (Google Benchmark). Run: build/bench/bench_control --benchmark_min_time=0.5
add_executable(bench_control bench_control.cpp)
target_link_libraries(bench_control PRIVATE netrec_control benchmark::benchmark netrec_options)
set_target_properties(bench_control PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
