# GNSS parser / encoder / position-source tests (labels: unit, integration; budget < 3 min total).
netrec_add_gtest(NAME test_gnss_files SOURCES test_gnss_files.cpp LIBS netrec_gnss LABELS integration TIMEOUT 120)
netrec_add_gtest(NAME test_gnss_pyref SOURCES test_pyref_agree.cpp LIBS netrec_gnss LABELS integration TIMEOUT 120)
netrec_add_gtest(NAME test_ubx_codec SOURCES test_ubx_codec.cpp LIBS netrec_gnss LABELS unit)
netrec_add_gtest(NAME test_stream_scanner SOURCES test_stream_scanner.cpp LIBS netrec_gnss LABELS unit)
netrec_add_gtest(NAME test_rtklib SOURCES test_rtklib.cpp LIBS netrec_gnss LABELS unit)
netrec_add_gtest(NAME test_nmea SOURCES test_nmea.cpp LIBS netrec_gnss LABELS unit)
netrec_add_gtest(NAME test_position_source SOURCES test_position_source.cpp LIBS netrec_gnss LABELS unit)
netrec_add_gtest(NAME test_rtklib_tools SOURCES test_rtklib_tools.cpp LIBS netrec_gnss netrec_bytestream Threads::Threads
                 LABELS integration TIMEOUT 120)
netrec_add_fuzzer(NAME fuzz_gnss_ubx SOURCES fuzz_ubx.cpp LIBS netrec_gnss CORPUS ${NETREC_TEST_DATA}/ubx)
netrec_add_fuzzer(NAME fuzz_gnss_nmea SOURCES fuzz_nmea.cpp LIBS netrec_gnss CORPUS ${NETREC_TEST_DATA}/nmea)
netrec_add_fuzzer(NAME fuzz_gnss_rtklib SOURCES fuzz_rtklib.cpp LIBS netrec_gnss CORPUS ${NETREC_TEST_DATA}/rtklib)
