# netrec_bytestream: byte sources (file, TCP client with reconnect, serial termios, LCM-fed queue).
add_library(netrec_bytestream src/byte_source.cpp src/lcm_bytes.cpp)
target_include_directories(netrec_bytestream PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(netrec_bytestream PUBLIC netrec_lcmtypes PRIVATE netrec_options)
