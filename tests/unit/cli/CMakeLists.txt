# The numeric option checks (common/cli), and the programs that use them
# refusing NaN, infinity and out-of-range values with exit code 2.
vdr_add_unit_test(test_cli_checks SOURCES test_checks.cpp LIBS vdr_cli)
target_compile_definitions(test_cli_checks PRIVATE VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(test_cli_checks svc_glove svc_kinematics svc_grasp vdr_launch)
