# vdr_viz without DDS: protocol, queues, conversions, geometry, static files
# (no sockets), and the server in process over loopback.
vdr_add_unit_test(test_viz
  SOURCES test_protocol.cpp test_hub.cpp test_conversions.cpp test_scene_builder.cpp
          test_static_files.cpp test_exporter.cpp test_access.cpp test_predictive.cpp
  LIBS vdr_viz vdr_model vdr_scene)

# The WebSocket and HTTP client of test_viz_server and viz_backpressure_test.
add_library(vdr_viz_test_client INTERFACE)
target_include_directories(vdr_viz_test_client INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vdr_viz_test_client INTERFACE Boost::headers Threads::Threads)

vdr_add_unit_test(test_viz_server SOURCES test_server.cpp LIBS vdr_viz vdr_viz_test_client)
