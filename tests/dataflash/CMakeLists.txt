netrec_add_gtest(NAME test_dataflash SOURCES test_dataflash.cpp LIBS netrec_dataflash LABELS unit)
netrec_add_fuzzer(NAME fuzz_dataflash SOURCES fuzz_dataflash.cpp LIBS netrec_dataflash CORPUS ${NETREC_TEST_DATA}/dataflash)
