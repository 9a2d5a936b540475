# The system's topics (names, IDL types, default QoS classes) and the QoS classes, without
# middleware: services, tools and tests name topics from this one list.
add_library(vdr_topics STATIC src/topics.cpp)
target_link_libraries(vdr_topics PRIVATE vdr_core)
target_include_directories(vdr_topics PUBLIC include)
