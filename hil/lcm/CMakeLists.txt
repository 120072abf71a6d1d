# LCM log reader/writer (resync, truncation), message bus (in-process / LCM / lossy), recorder.
add_library(netrec_lcmlog lcm_log_parser.cpp lcm_log_writer.cpp message_bus.cpp recorder.cpp)
target_include_directories(netrec_lcmlog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(netrec_lcmlog PUBLIC PkgConfig::LCM PRIVATE netrec_options)
