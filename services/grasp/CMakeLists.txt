# The IDL <-> library conversions, a library of their own so that unit tests
# reach them (tests/unit/services); included as "grasp/conversions.hpp".
add_library(vdr_grasp_conversions STATIC conversions.cpp world.cpp)
target_include_directories(vdr_grasp_conversions PUBLIC ${VDR_SOURCE_DIR}/services)
target_link_libraries(vdr_grasp_conversions PUBLIC vdr_service vdr_grasp vdr_scene vdr_model)

# The service as a library (run()), for its process and for vdr-compose.
add_library(vdr_grasp_service STATIC service.cpp)
target_link_libraries(vdr_grasp_service PUBLIC vdr_grasp_conversions)

add_executable(svc_grasp main.cpp)
set_target_properties(svc_grasp PROPERTIES OUTPUT_NAME vdr-grasp)
target_link_libraries(svc_grasp PRIVATE vdr_grasp_service)
target_compile_definitions(vdr_grasp_service PRIVATE VDR_SOURCE_DIR="${VDR_SOURCE_DIR}")
