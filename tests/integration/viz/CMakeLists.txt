# vdr-viz with the grasp pipeline as real processes (deploy/deployments/viz.yaml
# run by vdr-launch), one DDS domain per run (cmake/VdrTestDomains.cmake).
# viz_foxglove_test: a Node.js Foxglove client (foxglove_client.mjs, packages
# from package-lock.json: `npm ci --prefix tests/integration/viz`, with the
# official JSON schemas of @foxglove/schemas) checked against the pipeline's
# own samples. viz_backpressure_test: a client that
# never reads beside one that does.
find_program(VDR_NODE node)
if(NOT VDR_NODE)
  set(VDR_NODE "node-not-found")
endif()

add_library(vdr_viz_test_pipeline STATIC viz_pipeline.cpp)
target_link_libraries(vdr_viz_test_pipeline PUBLIC vdr_test_support vdr_dds vdr_launcher GTest::gtest)
target_compile_definitions(vdr_viz_test_pipeline PRIVATE VDR_SOURCE_DIR="${VDR_SOURCE_DIR}"
  VDR_LAUNCH="$<TARGET_FILE:vdr_launch>" VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

set(viz_pipeline_programs vdr_launch svc_glove svc_kinematics svc_collision svc_force svc_grasp svc_viz)

vdr_add_unit_test(viz_foxglove_test SOURCES viz_foxglove_test.cpp
                  LIBS vdr_viz_test_pipeline nlohmann_json::nlohmann_json LABEL integration)
vdr_test_domains(viz_foxglove_test TARGET viz_foxglove_test)
target_compile_definitions(viz_foxglove_test PRIVATE VDR_NODE="${VDR_NODE}")
add_dependencies(viz_foxglove_test ${viz_pipeline_programs})

# Two runs of the pipeline, VDR_TEST_DOMAIN and + 1: about 30 s,
# 70 s under the sanitizers, so its own timeout rather than
# vdr_add_unit_test's 120 s.
add_executable(viz_backpressure_test viz_backpressure_test.cpp)
target_link_libraries(viz_backpressure_test PRIVATE vdr_viz_test_pipeline vdr_viz_test_client
                      nlohmann_json::nlohmann_json GTest::gtest_main)
vdr_test_domains(viz_backpressure_test TARGET viz_backpressure_test)
gtest_discover_tests(viz_backpressure_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration TIMEOUT 240)
add_dependencies(viz_backpressure_test ${viz_pipeline_programs})

# viz_security_test: vdr-viz alone, probed with raw sockets: the token, path
# traversal, header and connection limits, idle clients, and package:// meshes
# outside the models folder. Each case starts its own vdr-viz.
add_executable(viz_security_test viz_security_test.cpp)
target_link_libraries(viz_security_test PRIVATE vdr_test_support vdr_viz_test_client
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(viz_security_test PRIVATE VDR_SOURCE_DIR="${VDR_SOURCE_DIR}"
                           VDR_VIZ="$<TARGET_FILE:svc_viz>")
vdr_test_domains(viz_security_test TARGET viz_security_test)
gtest_discover_tests(viz_security_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS integration TIMEOUT 120)
add_dependencies(viz_security_test svc_viz)
