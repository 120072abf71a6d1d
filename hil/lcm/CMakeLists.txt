# LCM log reader/writer (resync, truncation), message bus (in-process / LCM), recorder.
add_library(netrec_lcmlog lcm_log_parser.cpp lcm_log_writer.cpp)
target_include_directories(netrec_lcmlog PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(netrec_lcmlog PRIVATE netrec_options)
