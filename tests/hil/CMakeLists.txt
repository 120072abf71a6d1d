# Whole catches through the runner (label hil). Need the simulator and the runner.
if(TARGET netrec_runner)
  foreach(t test_hil_nominal test_hil_faults test_hil_signal)
    netrec_add_gtest(NAME ${t} SOURCES ${t}.cpp LIBS netrec_runner netrec_lcmlog LABELS hil TIMEOUT 300)
    add_dependencies(${t} netrec-hil netrec-replay)
  endforeach()
endif()
