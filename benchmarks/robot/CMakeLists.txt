# bench_robot: the robot's physics world (common/robot, MuJoCo): building it
# from the hand model and the scene, and one physics step of hand + cylinder +
# table without contact, with the cylinder resting on the table, and holding
# the cylinder in the section 7.2 grasp.
add_executable(bench_robot bench_robot.cpp)
target_link_libraries(bench_robot PRIVATE vdr_robot vdr_glove vdr_model benchmark::benchmark)
target_compile_definitions(bench_robot PRIVATE VDR_MODELS_DIR="${VDR_MODELS_DIR}"
                                               VDR_SOURCE_DIR="${VDR_SOURCE_DIR}")
