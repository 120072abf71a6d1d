# LCM log reader/writer (resync, truncation), message bus (in-process / LCM / lossy), recorder,
# the write-behind thread of the lockstep recorders.
add_library(netrec_lcmlog lcm_log_parser.cpp lcm_log_writer.cpp message_bus.cpp recorder.cpp write_behind.cpp)
target_include_directories(netrec_lcmlog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(netrec_lcmlog PUBLIC PkgConfig::LCM Threads::Threads PRIVATE netrec_options)
