# vdr-record and vdr-replay checked with the reference MCAP and OMG IDL
# readers from npm (check_recording.mjs; packages from package-lock.json:
# `npm ci --prefix tests/integration/mcap`). DDS domains 130..139.
find_program(VDR_NODE node)
if(NOT VDR_NODE)
  set(VDR_NODE "node-not-found")
endif()

# Domains VDR_TEST_DOMAIN .. + 2 (130..132).
vdr_add_unit_test(mcap_record_test SOURCES mcap_record_test.cpp sample_values.cpp
                  LIBS vdr_test_support vdr_dds vdr_mcap nlohmann_json::nlohmann_json
                  LABEL integration)
target_compile_definitions(mcap_record_test PRIVATE VDR_TEST_DOMAIN=130 VDR_NODE="${VDR_NODE}"
  VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(mcap_record_test svc_record svc_replay)
