# netrec-sim-bench: real-time factor of the paper's catch in lockstep (docs/PERFORMANCE.md).
add_executable(netrec-sim-bench sim_bench.cpp)
target_include_directories(netrec-sim-bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/sim)
target_link_libraries(netrec-sim-bench PRIVATE netrec_sim netrec_firmware netrec_cli netrec_scenario nlohmann_json::nlohmann_json Eigen3::Eigen
                      netrec_options)
