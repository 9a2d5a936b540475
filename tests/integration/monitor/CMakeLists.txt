# vdr-monitor's verbs against a running deployment (glove + kinematics through the launcher).
# Each test case runs its own deployment on its own domain, VDR_TEST_DOMAIN_BASE + 0..7; the
# last one runs deploy/deployments/grasp.yaml.
vdr_add_unit_test(monitor_verbs_test SOURCES monitor_verbs_test.cpp
                  LIBS vdr_test_support vdr_dds nlohmann_json::nlohmann_json LABEL integration)
vdr_test_domains(monitor_verbs_test TARGET monitor_verbs_test DEFINE VDR_TEST_DOMAIN_BASE)
target_compile_definitions(monitor_verbs_test PRIVATE
  VDR_LAUNCH="$<TARGET_FILE:vdr_launch>" VDR_MONITOR="$<TARGET_FILE:svc_monitor>"
  VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
# Cyclone DDS's ddsperf (Debian cyclonedds-tools) stands in for another vendor's endpoints.
find_program(VDR_DDSPERF ddsperf)
if(VDR_DDSPERF)
  target_compile_definitions(monitor_verbs_test PRIVATE VDR_DDSPERF="${VDR_DDSPERF}")
endif()
add_dependencies(monitor_verbs_test vdr_launch svc_glove svc_kinematics svc_collision svc_force
                 svc_grasp svc_monitor)
