netrec_add_gtest(NAME test_tension_calibration SOURCES test_calibration.cpp LIBS netrec_tension LABELS unit)
netrec_add_gtest(NAME test_tension_gimbal SOURCES test_gimbal.cpp LIBS netrec_tension LABELS unit)
netrec_add_gtest(NAME test_tension_frontend SOURCES test_frontend.cpp
                 LIBS netrec_tension netrec_tension_lcm netrec_fw_host LABELS unit)
