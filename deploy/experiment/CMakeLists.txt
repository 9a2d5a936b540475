# The space-link experiment (docs/experiments.md). vdr_experiment_lib: the figures of a run, the
# sweep's plan, summary, CSV files and plots, the chaos sweep's kill schedules, the topologies and
# each run's vdr-launch command, without DDS or processes (unit-tested in tests/unit/experiment);
# vdr-experiment: the program that runs the deployments with vdr-launch and records them.
add_library(vdr_experiment_lib STATIC
  src/chaos.cpp
  src/metrics.cpp
  src/sweep.cpp
  src/topology.cpp)
target_include_directories(vdr_experiment_lib PUBLIC include)
target_link_libraries(vdr_experiment_lib PUBLIC vdr_core vdr_stats vdr_launcher vdr_glove Eigen3::Eigen
                      PRIVATE vdr_plot)

add_executable(vdr_experiment src/main.cpp src/recorder.cpp)
set_target_properties(vdr_experiment PROPERTIES OUTPUT_NAME vdr-experiment)
target_link_libraries(vdr_experiment PRIVATE vdr_experiment_lib vdr_dds vdr_idl vdr_launcher
                                             vdr_glove CLI11::CLI11 nlohmann_json::nlohmann_json)
# The deploy folder when --deploy-dir is not given.
target_compile_definitions(vdr_experiment PRIVATE
  VDR_EXPERIMENT_DEFAULT_DEPLOY_DIR="${VDR_SOURCE_DIR}/deploy")
# It runs vdr-launch and the services from its own folder, the build's bin/.
if(NOT CMAKE_RUNTIME_OUTPUT_DIRECTORY)
  set_target_properties(vdr_experiment PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
