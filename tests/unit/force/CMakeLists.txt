vdr_add_unit_test(vdr_force_unit_tests
  SOURCES test_parameters.cpp test_deformation_friction.cpp test_force_model.cpp test_stamp_guard.cpp
  LIBS vdr_force)
