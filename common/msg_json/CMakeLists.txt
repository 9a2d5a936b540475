# Every IDL type as JSON, with the choices its readers differ on (enums as
# names or numbers, 64-bit integers as numbers or text): vdr-monitor echo,
# the viewer's channels and the MCAP tests' expected values. Sees the
# generated IDL types only, never the Fast DDS API.
add_library(vdr_msg_json STATIC src/msg_json.cpp)
target_include_directories(vdr_msg_json PUBLIC include)
target_link_libraries(vdr_msg_json PUBLIC vdr_idl nlohmann_json::nlohmann_json PRIVATE vdr_core)
