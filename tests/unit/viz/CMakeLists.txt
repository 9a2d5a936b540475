# vdr_viz without DDS: protocol, queues, conversions, geometry, static files
# (no sockets), and the server in process over loopback.
vdr_add_unit_test(test_viz
  SOURCES test_protocol.cpp test_hub.cpp test_conversions.cpp test_scene_builder.cpp
          test_static_files.cpp test_exporter.cpp
  LIBS vdr_viz vdr_model vdr_scene)

vdr_add_unit_test(test_viz_server SOURCES test_server.cpp LIBS vdr_viz Boost::headers Threads::Threads)
