# netrec_sim_sensors: sensor models that turn truth into device bytes (no Bullet).
add_library(netrec_sim_sensors
  src/random.cpp
  src/geodesy.cpp
  src/load_cell_model.cpp
  src/encoder_model.cpp
  src/gnss_model.cpp
  src/attitude_model.cpp)
target_include_directories(netrec_sim_sensors PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(netrec_sim_sensors PRIVATE netrec_options)
if(TARGET netrec_gnss)
  target_sources(netrec_sim_sensors PRIVATE src/gnss_encoder_netrec.cpp)
  target_link_libraries(netrec_sim_sensors PRIVATE netrec_gnss)
else()
  target_sources(netrec_sim_sensors PRIVATE src/gnss_encoder_none.cpp)
endif()
