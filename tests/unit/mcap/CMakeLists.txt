vdr_add_unit_test(vdr_mcap_unit_tests SOURCES test_mcap.cpp LIBS vdr_mcap)
