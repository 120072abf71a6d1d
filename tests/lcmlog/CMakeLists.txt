netrec_add_gtest(NAME test_lcm_log SOURCES test_lcm_log.cpp LIBS netrec_lcmlog PkgConfig::LCM LABELS unit)
netrec_add_fuzzer(NAME fuzz_lcm_log SOURCES fuzz_lcm_log.cpp LIBS netrec_lcmlog CORPUS ${NETREC_TEST_DATA}/lcm)
netrec_add_gtest(NAME test_message_bus SOURCES test_message_bus.cpp LIBS netrec_lcmlog LABELS unit)
netrec_add_gtest(NAME test_write_behind SOURCES test_write_behind.cpp LIBS netrec_lcmlog Threads::Threads LABELS unit)
