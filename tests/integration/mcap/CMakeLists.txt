# vdr-record and vdr-replay checked with the reference MCAP and OMG IDL
# readers from npm (check_recording.mjs; packages from package-lock.json:
# `npm ci --prefix tests/integration/mcap`). DDS domains: cmake/VdrTestDomains.cmake.
find_program(VDR_NODE node)
if(NOT VDR_NODE)
  set(VDR_NODE "node-not-found")
endif()

# Domains VDR_TEST_DOMAIN .. + 2. Every test case records in its
# own process (SetUpTestSuite) on the same domain, so the cases take a lock
# rather than run side by side under `ctest -j`.
add_executable(mcap_record_test mcap_record_test.cpp sample_values.cpp)
target_link_libraries(mcap_record_test PRIVATE vdr_test_support vdr_dds vdr_mcap vdr_msg_json
                      nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
vdr_test_domains(mcap_record_test TARGET mcap_record_test LOCK mcap_record_lock)
target_compile_definitions(mcap_record_test PRIVATE VDR_NODE="${VDR_NODE}"
  VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin" VDR_SOURCE_DIR="${VDR_SOURCE_DIR}")
gtest_discover_tests(mcap_record_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration TIMEOUT 120 RESOURCE_LOCK ${mcap_record_lock})
add_dependencies(mcap_record_test svc_record svc_replay)

# Section 7.2 live (VDR_TEST_DOMAIN) and replayed (+ 1); about 40 s.
vdr_add_unit_test(mcap_grasp_replay_test SOURCES mcap_grasp_replay_test.cpp
                  LIBS vdr_test_support vdr_dds vdr_mcap vdr_launcher LABEL integration)
vdr_test_domains(mcap_grasp_replay_test TARGET mcap_grasp_replay_test)
target_compile_definitions(mcap_grasp_replay_test PRIVATE
  VDR_LAUNCH="$<TARGET_FILE:vdr_launch>" VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
add_dependencies(mcap_grasp_replay_test svc_record svc_replay vdr_launch svc_glove svc_kinematics
                 svc_collision svc_force svc_grasp)
