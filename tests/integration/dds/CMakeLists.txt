vdr_add_unit_test(dds_test SOURCES dds_test.cpp LIBS vdr_dds LABEL integration)
vdr_test_domains(dds_test TARGET dds_test)
