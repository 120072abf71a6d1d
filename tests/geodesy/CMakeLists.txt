netrec_add_gtest(NAME test_geodesy SOURCES test_geodesy.cpp LIBS netrec_geodesy netrec_gnss LABELS unit)
