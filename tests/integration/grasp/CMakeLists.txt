# The paper's section 7.2 experiment. scenario_geometry_test: the scenarios
# against the hand model and the force and grasp libraries, in one process.
# grasp_pipeline_test: the same scenarios through the real services as
# separate processes (real binaries, one DDS domain per test, hard timeouts).
vdr_add_unit_test(grasp_scenario_geometry_test SOURCES scenario_geometry_test.cpp
                  LIBS vdr_glove vdr_kinematics vdr_model vdr_scene vdr_force vdr_grasp
                       vdr_collision vdr_core)

vdr_add_unit_test(grasp_pipeline_test SOURCES grasp_pipeline_test.cpp
                  LIBS vdr_test_support vdr_dds vdr_launcher vdr_glove Eigen3::Eigen LABEL integration)
# One DDS domain per test case: VDR_TEST_DOMAIN, + 1, + 2, and the composed run's.
vdr_test_domains(grasp_pipeline_test TARGET grasp_pipeline_test)
vdr_test_domains(grasp_pipeline_test_composed TARGET grasp_pipeline_test
                 DEFINE VDR_TEST_DOMAIN_COMPOSED)
vdr_test_domains(grasp_fault_test TARGET grasp_pipeline_test DEFINE VDR_TEST_DOMAIN_FAULTS)
vdr_test_domains(grasp_pipeline_test_four_finger TARGET grasp_pipeline_test
                 DEFINE VDR_TEST_DOMAIN_FOUR_FINGER)
vdr_test_domains(grasp_pipeline_test_secured TARGET grasp_pipeline_test
                 DEFINE VDR_TEST_DOMAIN_SECURED)
vdr_test_domains(grasp_two_hosts_test TARGET grasp_pipeline_test DEFINE VDR_TEST_DOMAIN_TWO_HOSTS)
vdr_test_domains(grasp_two_hosts_moon_test TARGET grasp_pipeline_test
                 DEFINE VDR_TEST_DOMAIN_TWO_HOSTS_MOON)
target_compile_definitions(grasp_pipeline_test PRIVATE
  VDR_LAUNCH="$<TARGET_FILE:vdr_launch>" VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(grasp_pipeline_test vdr_launch svc_glove svc_kinematics svc_collision svc_force
                 svc_grasp svc_compose svc_discovery_server)

# How the grasp pose of the scenarios was found (run by hand, not a test):
# build/<dir>/bin/grasp_pose_design [--hand vdr_hand|four_finger] prints the wrist pose and the
# closed joints.
add_executable(grasp_pose_design grasp_pose_design.cpp)
target_link_libraries(grasp_pose_design PRIVATE vdr_kinematics vdr_model vdr_collision)
target_compile_definitions(grasp_pose_design PRIVATE VDR_MODELS_DIR="${VDR_MODELS_DIR}")

# Exclusive ownership of ObjectState: vdr-grasp, a rival writer with another
# ownership strength (a process of its own), and the test's reader.
add_executable(object_state_rival object_state_rival.cpp)
set_target_properties(object_state_rival PROPERTIES OUTPUT_NAME object-state-rival)
target_link_libraries(object_state_rival PRIVATE vdr_dds vdr_idl CLI11::CLI11)
vdr_add_unit_test(grasp_object_ownership_test SOURCES object_ownership_test.cpp
                  LIBS vdr_test_support vdr_dds vdr_idl LABEL integration)
vdr_test_domains(grasp_object_ownership_test TARGET grasp_object_ownership_test)
target_compile_definitions(grasp_object_ownership_test PRIVATE
  VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(grasp_object_ownership_test object_state_rival svc_grasp)

# The same grasp with the four-finger hand (deploy/models/vdr_four_finger_description):
# design check of deploy/glove/scenario_cylinder_four_finger.yaml (grasp_pose_design --hand four_finger).
vdr_add_unit_test(grasp_scenario_geometry_four_finger_test
                  SOURCES scenario_geometry_four_finger_test.cpp
                  LIBS vdr_glove vdr_kinematics vdr_model vdr_scene vdr_force vdr_grasp
                       vdr_collision vdr_core)
