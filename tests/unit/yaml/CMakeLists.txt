vdr_add_unit_test(test_yaml SOURCES test_yaml.cpp test_fields.cpp LIBS vdr_yaml)
