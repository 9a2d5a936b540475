# MCAP files (https://mcap.dev/spec): a chunked, indexed writer and the
# sequential, CRC-checking reader that replay needs. Pure library: no DDS.
add_library(vdr_mcap STATIC src/crc32.cpp src/writer.cpp src/reader.cpp)
target_include_directories(vdr_mcap PUBLIC include)
target_link_libraries(vdr_mcap PRIVATE PkgConfig::ZSTD)
