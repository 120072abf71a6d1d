# LCM message types of everything that crosses a process (docs/MESSAGES.md).
# Generated at build time with lcm-gen into the build tree; use target netrec_lcmtypes
# and #include "netrec/vehicle_state_t.hpp".
file(GLOB NETREC_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(_out ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(_hpps)
foreach(_f ${NETREC_LCM_FILES})
  get_filename_component(_n ${_f} NAME_WE)
  list(APPEND _hpps ${_out}/netrec/${_n}.hpp)
endforeach()
add_custom_command(OUTPUT ${_hpps}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${_out} ${NETREC_LCM_FILES}
  COMMAND ${LCM_GEN} --python --ppath ${_out}/python ${NETREC_LCM_FILES}
  DEPENDS ${NETREC_LCM_FILES}
  COMMENT "lcm-gen: netrec message types")
add_custom_target(netrec_lcmtypes_gen DEPENDS ${_hpps})
add_library(netrec_lcmtypes INTERFACE)
add_dependencies(netrec_lcmtypes netrec_lcmtypes_gen)
# SYSTEM: lcm-gen output does not compile clean under -Wpedantic (void* vs function pointer).
target_include_directories(netrec_lcmtypes SYSTEM INTERFACE ${_out})
target_link_libraries(netrec_lcmtypes INTERFACE PkgConfig::LCM)
set(NETREC_LCM_PYTHON_DIR ${_out}/python CACHE INTERNAL "")
