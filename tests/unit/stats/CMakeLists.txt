vdr_add_unit_test(vdr_stats_tests SOURCES test_stats.cpp LIBS vdr_stats)
