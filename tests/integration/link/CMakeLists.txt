# The space link (docs/space_link.md) through Fast DDS; the model without a network is tested in
# tests/unit/link. link_test and link_bypass_test run participants of both segments in one
# process, each test case on its own DDS domain (cmake/VdrTestDomains.cmake).

vdr_add_unit_test(link_test SOURCES link_test.cpp LIBS vdr_dds vdr_idl LABEL integration)
vdr_test_domains(link_test TARGET link_test)
vdr_test_domains(link_outage_test TARGET link_test DEFINE VDR_TEST_DOMAIN_OUTAGE)
target_compile_definitions(link_test PRIVATE
  VDR_LINK_TEST_PROFILES="${CMAKE_CURRENT_SOURCE_DIR}/link_test_profiles.xml")

vdr_add_unit_test(link_bypass_test SOURCES link_bypass_test.cpp LIBS vdr_dds vdr_idl
  LABEL integration)
vdr_test_domains(link_bypass_test TARGET link_bypass_test)

# The system's own profiles across the link (docs/qos.md): tiers, no lost state
# or event over the Moon link with loss, stale commands dropped.
vdr_add_unit_test(link_qos_test SOURCES link_qos_test.cpp LIBS vdr_dds vdr_idl LABEL integration)
vdr_test_domains(link_qos_test TARGET link_qos_test)
