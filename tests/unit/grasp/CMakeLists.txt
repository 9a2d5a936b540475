vdr_add_unit_test(vdr_grasp_unit_tests
  SOURCES test_lp.cpp test_wrench_space.cpp test_conditions.cpp test_object_frame.cpp
          test_parameters.cpp test_grasp_controller.cpp
          test_hull_reuse.cpp
  LIBS vdr_grasp)
