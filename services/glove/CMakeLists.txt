# The IDL <-> library conversions, a library of their own so that unit tests
# reach them (tests/unit/services); included as "glove/conversions.hpp".
add_library(vdr_glove_conversions STATIC conversions.cpp)
target_include_directories(vdr_glove_conversions PUBLIC ${VDR_SOURCE_DIR}/services)
target_link_libraries(vdr_glove_conversions PUBLIC vdr_service vdr_glove)

# The service as a library (run()), for its process and for vdr-compose.
add_library(vdr_glove_service STATIC service.cpp)
target_link_libraries(vdr_glove_service PUBLIC vdr_glove_conversions)

add_executable(svc_glove main.cpp)
set_target_properties(svc_glove PROPERTIES OUTPUT_NAME vdr-glove)
target_link_libraries(svc_glove PRIVATE vdr_glove_service)
