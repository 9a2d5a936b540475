# The only library that includes Fast DDS.
add_library(vdr_dds STATIC src/dds.cpp src/discovery.cpp src/link_transport.cpp
                           src/profiles_file.cpp src/raw.cpp src/security.cpp src/shutdown.cpp)
target_include_directories(vdr_dds PUBLIC include)
target_link_libraries(vdr_dds PUBLIC vdr_idl vdr_link vdr_topics Threads::Threads
                        PRIVATE fastrtps fastcdr OpenSSL::Crypto)
target_compile_definitions(vdr_dds PRIVATE
  VDR_DEFAULT_PROFILES_FILE="${VDR_SOURCE_DIR}/deploy/qos/vdr_profiles.xml")
