add_executable(svc_monitor main.cpp verbs.cpp yaml.cpp)
set_target_properties(svc_monitor PROPERTIES OUTPUT_NAME vdr-monitor)
target_link_libraries(svc_monitor PRIVATE vdr_service vdr_model vdr_core vdr_stats vdr_msg_json nlohmann_json::nlohmann_json)
target_compile_definitions(svc_monitor PRIVATE VDR_SOURCE_DIR="${VDR_SOURCE_DIR}")
