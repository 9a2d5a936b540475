# The IDL <-> library conversions, a library of their own so that unit tests
# reach them (tests/unit/services); included as "force/conversions.hpp".
add_library(vdr_force_conversions STATIC conversions.cpp)
target_include_directories(vdr_force_conversions PUBLIC ${VDR_SOURCE_DIR}/services)
target_link_libraries(vdr_force_conversions PUBLIC vdr_service vdr_force vdr_model)

# The service as a library (run()), for its process and for vdr-compose.
add_library(vdr_force_service STATIC service.cpp)
target_link_libraries(vdr_force_service PUBLIC vdr_force_conversions)

add_executable(svc_force main.cpp)
set_target_properties(svc_force PROPERTIES OUTPUT_NAME vdr-force)
target_link_libraries(svc_force PRIVATE vdr_force_service)
