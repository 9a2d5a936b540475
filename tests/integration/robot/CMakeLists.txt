# vdr-robot across the link (docs/robot.md): the local topology with the robot in space, with no
# delay and with the Moon link; the gate's refusals, hold and resume as the robot acknowledges
# them; and the VE's outputs with and without the robot. Real processes, one DDS domain each.
vdr_add_unit_test(robot_pipeline_test SOURCES robot_pipeline_test.cpp
                  LIBS vdr_test_support vdr_dds vdr_launcher vdr_glove vdr_glove_conversions
                       Eigen3::Eigen
                  LABEL integration)
vdr_test_domains(robot_pipeline_test TARGET robot_pipeline_test)
vdr_test_domains(robot_pipeline_test_gate TARGET robot_pipeline_test DEFINE VDR_TEST_DOMAIN_GATE)
target_compile_definitions(robot_pipeline_test PRIVATE
  VDR_LAUNCH="$<TARGET_FILE:vdr_launch>" VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(robot_pipeline_test vdr_launch svc_glove svc_kinematics svc_collision svc_force
                 svc_grasp svc_robot)
