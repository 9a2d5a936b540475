vdr_add_unit_test(test_core SOURCES test_segment.cpp LIBS vdr_core)
