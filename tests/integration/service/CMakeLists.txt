# The service skeleton (services/service) in one process: inputs handled on the
# service's thread, the shutdown guard, a listener's exception as a message,
# the drain at the end. One ctest per test case, so that each has its own
# process (a shutdown request is process-wide).
vdr_add_unit_test(service_skeleton_test SOURCES service_skeleton_test.cpp LIBS vdr_service
                  LABEL integration)
vdr_test_domains(service_skeleton_test TARGET service_skeleton_test)
