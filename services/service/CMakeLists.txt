# The services' shared library: the service skeleton (vdr/service/service.hpp),
# the shared DDS options, IDL <-> Eigen conversions, logging.
add_library(vdr_service STATIC src/common.cpp src/service.cpp)
target_include_directories(vdr_service PUBLIC include)
target_link_libraries(vdr_service PUBLIC vdr_dds vdr_topics vdr_cli vdr_idl Eigen3::Eigen CLI11::CLI11 PRIVATE vdr_core)
