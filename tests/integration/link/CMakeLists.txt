# The space link (docs/space_link.md). link_config_test needs no network;
# link_test and link_bypass_test run participants of both segments in one
# process, each test case on its own DDS domain (181..187).
vdr_add_unit_test(link_config_test SOURCES link_config_test.cpp LIBS vdr_dds LABEL unit)

vdr_add_unit_test(link_test SOURCES link_test.cpp LIBS vdr_dds vdr_idl LABEL integration)
target_compile_definitions(link_test PRIVATE VDR_TEST_DOMAIN=181
  VDR_LINK_TEST_PROFILES="${CMAKE_CURRENT_SOURCE_DIR}/link_test_profiles.xml")

vdr_add_unit_test(link_bypass_test SOURCES link_bypass_test.cpp LIBS vdr_dds vdr_idl
  LABEL integration)
target_compile_definitions(link_bypass_test PRIVATE VDR_TEST_DOMAIN=185)

# The system's own profiles across the link (docs/qos.md): tiers, no lost state
# or event over the Moon link with loss, stale commands dropped (188..190).
vdr_add_unit_test(link_qos_test SOURCES link_qos_test.cpp LIBS vdr_dds vdr_idl LABEL integration)
target_compile_definitions(link_qos_test PRIVATE VDR_TEST_DOMAIN=188)
