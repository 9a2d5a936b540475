# Multi-process tests: real binaries, one DDS domain per test, hard timeouts.
vdr_add_unit_test(pipeline_test SOURCES pipeline_test.cpp
                  LIBS vdr_test_support vdr_dds vdr_model vdr_kinematics LABEL integration)
vdr_test_domains(pipeline_test TARGET pipeline_test)
target_compile_definitions(pipeline_test PRIVATE
  VDR_LAUNCH="$<TARGET_FILE:vdr_launch>" VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(pipeline_test vdr_launch svc_glove svc_kinematics)

vdr_add_unit_test(glove_udp_test SOURCES glove_udp_test.cpp
                  LIBS vdr_test_support vdr_dds vdr_glove LABEL integration)
vdr_test_domains(glove_udp_test TARGET glove_udp_test)
target_compile_definitions(glove_udp_test PRIVATE
  VDR_GLOVE="$<TARGET_FILE:svc_glove>")
add_dependencies(glove_udp_test svc_glove)

# One commanding source: the glove and kinematics as processes, a rogue HandCommand writer in the test.
vdr_add_unit_test(command_source_test SOURCES command_source_test.cpp
                  LIBS vdr_test_support vdr_dds LABEL integration)
vdr_test_domains(command_source_test TARGET command_source_test)
target_compile_definitions(command_source_test PRIVATE VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(command_source_test svc_glove svc_kinematics)

# vdr-force against ContactSets stamped in the future or absurdly deep.
vdr_add_unit_test(force_stamps_test SOURCES force_stamps_test.cpp
                  LIBS vdr_test_support vdr_dds LABEL integration)
vdr_test_domains(force_stamps_test TARGET force_stamps_test)
target_compile_definitions(force_stamps_test PRIVATE VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(force_stamps_test svc_force)
