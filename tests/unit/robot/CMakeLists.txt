vdr_add_unit_test(test_robot_sim SOURCES test_robot_sim.cpp test_command_gate.cpp test_robot_config.cpp
                  LIBS vdr_robot vdr_glove vdr_model)
