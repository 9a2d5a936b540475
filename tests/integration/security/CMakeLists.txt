# DDS Security (docs/security.md): real services and probes, one process per participant, with the
# material of deploy/security/vdr-pki; a raw-socket capture of the wire (needs CAP_NET_RAW).
add_executable(security_probe security_probe.cpp)
set_target_properties(security_probe PROPERTIES OUTPUT_NAME security-probe)
target_link_libraries(security_probe PRIVATE vdr_dds vdr_idl CLI11::CLI11)

add_executable(udp_capture udp_capture.cpp)
set_target_properties(udp_capture PROPERTIES OUTPUT_NAME udp-capture)
target_link_libraries(udp_capture PRIVATE CLI11::CLI11)

vdr_add_unit_test(security_test SOURCES security_test.cpp
                  LIBS vdr_test_support vdr_dds vdr_idl LABEL integration)
vdr_test_domains(security_test TARGET security_test)
target_compile_definitions(security_test PRIVATE
  VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin" VDR_PKI="${VDR_SOURCE_DIR}/deploy/security/vdr-pki")
add_dependencies(security_test security_probe udp_capture svc_kinematics)
