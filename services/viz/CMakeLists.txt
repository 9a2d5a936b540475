# vdr-viz: the scene and every topic for people (the web page in web/) and
# tools (the Foxglove WebSocket protocol), on one HTTP + WebSocket port.
# vdr_viz holds everything that can be tested without DDS; main.cpp wires
# the DDS readers to it.
add_library(vdr_viz STATIC
  src/access.cpp
  src/channels.cpp
  src/conversions.cpp
  src/exporter.cpp
  src/hub.cpp
  src/predictive.cpp
  src/protocol.cpp
  src/scene_builder.cpp
  src/server.cpp
  src/static_files.cpp
  src/topic_stats.cpp)
target_include_directories(vdr_viz PUBLIC include)
target_link_libraries(vdr_viz
  PUBLIC vdr_idl vdr_dds vdr_model vdr_scene nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE vdr_core vdr_msg_json vdr_stats Boost::headers Threads::Threads)

add_executable(svc_viz main.cpp)
set_target_properties(svc_viz PROPERTIES OUTPUT_NAME vdr-viz)
target_link_libraries(svc_viz PRIVATE vdr_viz vdr_service vdr_scene vdr_model)
target_compile_definitions(svc_viz PRIVATE VDR_SOURCE_DIR="${VDR_SOURCE_DIR}"
                                           VDR_VIZ_WEB_ROOT="${CMAKE_SOURCE_DIR}/services/viz/web")
