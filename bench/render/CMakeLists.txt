# Snapshot cost: OSMesa render + PNG encode at 1280x720 (target <= 30 ms per snapshot).
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE netrec_render netrec_options)
