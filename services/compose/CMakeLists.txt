add_executable(svc_compose main.cpp)
set_target_properties(svc_compose PROPERTIES OUTPUT_NAME vdr-compose)
target_link_libraries(svc_compose PRIVATE vdr_glove_service vdr_kinematics_service
                                          vdr_collision_service vdr_force_service
                                          vdr_grasp_service)
