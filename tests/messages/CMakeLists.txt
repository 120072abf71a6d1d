netrec_add_gtest(NAME test_lcm_messages SOURCES test_lcm_messages.cpp LIBS netrec_lcmtypes LABELS unit)
