# Simulator tests. Unit: config parser, random/wind, pacer, sensor models decoded by the real
# drivers and firmware, the arrest window, the stalled wing. Integration: the Bullet world against the paper's physics (< 1 min).
set(_sim_unit_libs netrec_sim tomlplusplus::tomlplusplus Eigen3::Eigen)
set(_sim_unit_defs)
foreach(_t netrec_gnss netrec_tension netrec_fw_host netrec_firmware netrec_can)
  if(TARGET ${_t})
    list(APPEND _sim_unit_libs ${_t})
  endif()
endforeach()
netrec_add_gtest(NAME test_sim_unit
  SOURCES test_sim_config.cpp test_sim_random_wind.cpp test_sim_pacer.cpp test_sim_sensors.cpp test_sim_autopilot.cpp test_sim_net_material.cpp
          test_sim_arrest_window.cpp test_sim_airframe_outline.cpp test_sim_aircraft_aero.cpp test_sim_net_snap.cpp
  LIBS ${_sim_unit_libs}
  LABELS unit)
if(TARGET netrec_gnss)
  target_compile_definitions(test_sim_unit PRIVATE NETREC_SIM_HAVE_GNSS=1)
endif()
if(TARGET netrec_tension AND TARGET netrec_fw_host)
  target_compile_definitions(test_sim_unit PRIVATE NETREC_SIM_HAVE_TENSION=1)
endif()

set(_sim_world_libs netrec_sim netrec_firmware Eigen3::Eigen)  # netrec_firmware: catch_metrics.h's load-cell filter
if(TARGET netrec_sim_scene)
  list(APPEND _sim_world_libs netrec_sim_scene)
endif()
netrec_add_gtest(NAME test_sim_world
  SOURCES test_sim_world.cpp
  LIBS ${_sim_world_libs}
  LABELS integration
  TIMEOUT 600)
if(TARGET netrec_sim_scene)
  target_compile_definitions(test_sim_world PRIVATE NETREC_SIM_HAVE_SCENE=1)
endif()

# The convergence contract (issue 12): three metered catches, net x2 and rate x2.
netrec_add_gtest(NAME test_sim_convergence
  SOURCES test_sim_convergence.cpp
  LIBS netrec_sim netrec_firmware Eigen3::Eigen
  LABELS integration
  TIMEOUT 900)

netrec_add_fuzzer(NAME fuzz_sim_config SOURCES fuzz_sim_config.cpp LIBS netrec_sim tomlplusplus::tomlplusplus
                  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/sim_config)
