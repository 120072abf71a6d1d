# netrec-sim: the simulator + sensor chain as a real-time LCM process.
if(TARGET netrec_runner)
  add_executable(netrec-sim netrec_sim_main.cpp)
  target_link_libraries(netrec-sim PRIVATE netrec_runner CLI11::CLI11 netrec_options)
endif()
