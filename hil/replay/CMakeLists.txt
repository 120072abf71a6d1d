# netrec-replay: logs -> drivers -> controller -> new LCM log, compared with the recorded setpoints.
add_library(netrec_replay compare.cpp)
target_include_directories(netrec_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(netrec_replay PUBLIC netrec_io netrec_lcmlog nlohmann_json::nlohmann_json PRIVATE netrec_options)
add_executable(netrec-replay netrec_replay_main.cpp)
target_link_libraries(netrec-replay PRIVATE netrec_replay CLI11::CLI11 tomlplusplus::tomlplusplus netrec_options)
