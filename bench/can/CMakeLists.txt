# CAN decode + calibration throughput vs a 1 Mbit/s bus. Run: build/bench/bench_can --benchmark_min_time=0.5
add_executable(bench_can bench_can.cpp)
target_link_libraries(bench_can PRIVATE netrec_tension netrec_fw_host netrec_can benchmark::benchmark netrec_options)
target_compile_definitions(bench_can PRIVATE NETREC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(bench_can PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
