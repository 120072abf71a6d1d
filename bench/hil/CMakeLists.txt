# HIL loop benchmarks (figures in docs/PERFORMANCE.md, section "HIL runner").
if(TARGET netrec_runner)
  add_executable(bench_hil_lockstep bench_hil_lockstep.cpp)
  target_link_libraries(bench_hil_lockstep PRIVATE netrec_runner netrec_options)
  target_compile_definitions(bench_hil_lockstep PRIVATE NETREC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(bench_hil_lockstep PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endif()
