add_executable(svc_monitor main.cpp verbs.cpp msg_json.cpp)
set_target_properties(svc_monitor PROPERTIES OUTPUT_NAME vdr-monitor)
target_link_libraries(svc_monitor PRIVATE vdr_service vdr_core nlohmann_json::nlohmann_json)
