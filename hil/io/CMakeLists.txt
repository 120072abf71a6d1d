# Controller I/O: LCM <-> controller conversions, input sources + URL factory, the controller node.
add_library(netrec_io conversions.cpp input_assembler.cpp controller_node.cpp sources.cpp log_driver.cpp)
target_include_directories(netrec_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(netrec_io PUBLIC netrec_control netrec_lcmlog netrec_lcmtypes netrec_dataflash PRIVATE netrec_options)
