# The space link (docs/space_link.md) without middleware: its parameters, presets, the parser
# of link strings, the QoS tiers and the model that decides each datagram. vdr_dds applies it
# in its transport; the launcher names the segments with it.
add_library(vdr_link STATIC src/link.cpp)
target_link_libraries(vdr_link PRIVATE vdr_core)
target_include_directories(vdr_link PUBLIC include)
