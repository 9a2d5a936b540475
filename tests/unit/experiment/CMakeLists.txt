# The figures of a run, the sweep's plan, summary, files and plots and the chaos sweep's kill
# schedules (deploy/experiment), without processes or DDS; vdr_link to check that every link string parses.
vdr_add_unit_test(vdr_experiment_tests
  SOURCES test_chaos.cpp test_metrics.cpp test_sweep.cpp test_topology.cpp
  LIBS vdr_experiment_lib vdr_link vdr_dds)
