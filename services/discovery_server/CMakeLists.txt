# vdr-discovery-server: the Fast DDS Discovery Server of a `discovery: server` deployment, run by
# vdr-launch on each host that has a discovery_server (docs/deployment.md).
add_executable(svc_discovery_server main.cpp)
set_target_properties(svc_discovery_server PROPERTIES OUTPUT_NAME vdr-discovery-server)
target_link_libraries(svc_discovery_server PRIVATE vdr_dds vdr_cli CLI11::CLI11)
