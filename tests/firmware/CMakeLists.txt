netrec_add_gtest(NAME test_fw_parts SOURCES test_fw_parts.cpp LIBS netrec_firmware LABELS unit)
netrec_add_gtest(NAME test_fw_node SOURCES test_fw_node.cpp LIBS netrec_fw_host LABELS unit)
