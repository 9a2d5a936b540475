vdr_add_unit_test(vdr_plot_tests SOURCES test_plot.cpp LIBS vdr_plot)
