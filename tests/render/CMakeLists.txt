netrec_add_gtest(NAME test_render SOURCES test_render.cpp LIBS netrec_render LABELS integration)
