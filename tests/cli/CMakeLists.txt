# The command-line contract of every binary (docs/DEVELOPING.md): exit 2 with a message naming
# the file / flag / value for a missing input file, a bad flag and a bad value; --print-config
# gives the same effective configuration in every binary that reads a scenario.
set(_cli_bins netrec-hil netrec-sim netrec-controller netrec-replay netrec-plan netrec-campaign netrec-bench
    netrec-log netrec-sensor-node netrec-gnss)
set(_cli_have)
foreach(_b ${_cli_bins})
  if(TARGET ${_b})
    list(APPEND _cli_have ${_b})
  endif()
endforeach()
netrec_add_gtest(NAME test_cli_contract SOURCES test_cli_contract.cpp LIBS netrec_cli LABELS unit)
add_dependencies(test_cli_contract ${_cli_have})
# netrec-sim-bench is a bench (bench/, added after tests/): only with NETREC_BUILD_BENCH (the
# sanitizer stage builds without it); a generator expression, since the target is defined later.
if(NETREC_BUILD_BENCH)
  target_compile_definitions(test_cli_contract PRIVATE $<$<TARGET_EXISTS:netrec-sim-bench>:NETREC_HAVE_SIM_BENCH=1>)
endif()
