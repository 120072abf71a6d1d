# netrec-bench against the simulated node with a known truth (label integration: firmware host
# build + drivers + the binary), and the stimulus parser's fuzz target.
if(NOT TARGET netrec_bench)
  return()
endif()
netrec_add_gtest(NAME test_bench_tool SOURCES test_bench_tool.cpp LIBS netrec_bench LABELS integration TIMEOUT 120)
add_dependencies(test_bench_tool netrec-bench)
netrec_add_fuzzer(NAME fuzz_bench_stimulus SOURCES fuzz_bench_stimulus.cpp LIBS netrec_bench
                  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/data)
