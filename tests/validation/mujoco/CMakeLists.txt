# The section 7.1 press in MuJoCo (deploy/validation, common/robot): a second
# reference for the contact force, its agreement asserted.
vdr_add_unit_test(test_mujoco_validation
  SOURCES test_mujoco_validation.cpp
  LIBS vdr_validation_mujoco vdr_robot vdr_model
  LABEL validation)
