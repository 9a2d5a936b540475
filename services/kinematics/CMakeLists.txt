# The IDL <-> library conversions, a library of their own so that unit tests
# reach them (tests/unit/services); included as "kinematics/conversions.hpp".
add_library(vdr_kinematics_conversions STATIC conversions.cpp)
target_include_directories(vdr_kinematics_conversions PUBLIC ${VDR_SOURCE_DIR}/services)
target_link_libraries(vdr_kinematics_conversions PUBLIC vdr_service vdr_kinematics vdr_model)

# The service as a library (run()), for its process and for vdr-compose.
add_library(vdr_kinematics_service STATIC service.cpp)
target_link_libraries(vdr_kinematics_service PUBLIC vdr_kinematics_conversions)

add_executable(svc_kinematics main.cpp)
set_target_properties(svc_kinematics PROPERTIES OUTPUT_NAME vdr-kinematics)
target_link_libraries(svc_kinematics PRIVATE vdr_kinematics_service)
