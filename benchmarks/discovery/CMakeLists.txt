# Discovery time with multicast (simple discovery) and with a discovery server, for N
# participants in one process (docs/deployment.md, "Scale").
add_executable(bench_discovery bench_discovery.cpp)
target_link_libraries(bench_discovery PRIVATE vdr_dds vdr_idl vdr_stats CLI11::CLI11)
