# bench_kinematics: forward kinematics of the shipped hand per cycle.
add_executable(bench_kinematics bench_kinematics.cpp)
target_link_libraries(bench_kinematics PRIVATE vdr_kinematics vdr_model benchmark::benchmark)
target_compile_definitions(bench_kinematics PRIVATE VDR_MODELS_DIR="${VDR_MODELS_DIR}")
