# netrec_control: the recovery controller as a pure library (Eigen; toml++ only for config
# parsing). No LCM, no transport, no simulator, no clock: see recovery_controller.h.
add_library(netrec_control
  recovery_controller.cpp
)
target_include_directories(netrec_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(netrec_control PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus PRIVATE netrec_options)
