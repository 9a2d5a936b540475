# The section 7.1 force validation (deploy/validation): a ctest that asserts
# the bars.
vdr_add_unit_test(test_force_validation
  SOURCES test_force_validation.cpp
  LIBS vdr_validation
  LABEL validation)
