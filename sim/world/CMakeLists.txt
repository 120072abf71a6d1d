# netrec_sim: the Bullet world of the recovery (multirotors, wires, net, hooked aircraft, wind),
# its configuration parser and the real-time pacer. docs/SIMULATOR.md.
add_library(netrec_sim
  src/sim_config.cpp
  src/world.cpp
  src/net_body.cpp
  src/wires.cpp
  src/capture.cpp
  src/frame_rebase.cpp
  src/sensor_schedule.cpp
  src/impact_record.cpp
  src/impact_model.cpp
  src/mass_spring_net.cpp
  src/net_material.cpp
  src/pacer.cpp
  src/truth.cpp
  src/autopilot.cpp
  src/dryden.cpp
  src/aircraft_aero.cpp
  src/net_geometry.cpp
  src/hook_hold.cpp
  src/arrest_window.cpp
  src/airframe_outline.cpp)
target_include_directories(netrec_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(netrec_sim PUBLIC netrec_sim_sensors netrec_config PRIVATE netrec_bullet Eigen3::Eigen tomlplusplus::tomlplusplus netrec_options)

# Scene export for the renderer (sim/render/include/netrec/render/scene.h), only when that component exists.
if(TARGET netrec_render)
  add_library(netrec_sim_scene src/scene_export.cpp)
  target_link_libraries(netrec_sim_scene PUBLIC netrec_sim netrec_render PRIVATE netrec_options)
endif()
