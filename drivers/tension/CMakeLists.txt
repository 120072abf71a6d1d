# netrec_tension: LSB200 load-cell calibration, MTS-360 gimbal kinematics, CAN frontend.
# netrec_tension_lcm: WireTension -> netrec::wire_tension_t for publishers.
add_library(netrec_tension src/calibration.cpp src/gimbal.cpp src/frontend.cpp)
target_include_directories(netrec_tension PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(netrec_tension PUBLIC netrec_can netrec_firmware Eigen3::Eigen
                                     PRIVATE nlohmann_json::nlohmann_json netrec_options)

add_library(netrec_tension_lcm src/lcm_adapter.cpp)
target_link_libraries(netrec_tension_lcm PUBLIC netrec_tension netrec_lcmtypes PRIVATE netrec_options)
