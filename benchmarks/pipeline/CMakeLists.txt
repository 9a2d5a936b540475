# The pipeline benchmark: a program of its own (not Google Benchmark), which
# starts the services' real binaries; `cmake --build --preset release --target
# bench_pipeline` builds it with everything it runs.
add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE vdr_kinematics_conversions vdr_stats vdr_launcher
                      nlohmann_json::nlohmann_json)
target_compile_definitions(bench_pipeline PRIVATE VDR_SOURCE_DIR="${VDR_SOURCE_DIR}")
add_dependencies(bench_pipeline svc_glove svc_kinematics svc_collision svc_force svc_grasp
                 svc_compose)
