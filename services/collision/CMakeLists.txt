# The IDL <-> library conversions, a library of their own so that unit tests
# reach them (tests/unit/services); included as "collision/conversions.hpp".
add_library(vdr_collision_conversions STATIC conversions.cpp bodies.cpp)
target_include_directories(vdr_collision_conversions PUBLIC ${VDR_SOURCE_DIR}/services)
target_link_libraries(vdr_collision_conversions PUBLIC vdr_service vdr_collision vdr_scene vdr_model vdr_kinematics)

# The service as a library (run()), for its process and for vdr-compose.
add_library(vdr_collision_service STATIC service.cpp)
target_link_libraries(vdr_collision_service PUBLIC vdr_collision_conversions)

add_executable(svc_collision main.cpp)
set_target_properties(svc_collision PROPERTIES OUTPUT_NAME vdr-collision)
target_link_libraries(svc_collision PRIVATE vdr_collision_service)
target_compile_definitions(vdr_collision_service PRIVATE VDR_SOURCE_DIR="${VDR_SOURCE_DIR}")
