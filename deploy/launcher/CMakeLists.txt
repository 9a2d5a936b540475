# vdr_launcher: deployment files, the supervisor and the command line, as a library so that the
# unit tests reach it; vdr-launch is the thin program on top.
add_library(vdr_launcher STATIC
  src/cli.cpp
  src/deployment.cpp
  src/expand.cpp
  src/process.cpp
  src/restart.cpp
  src/state.cpp
  src/supervisor.cpp
  src/systemd.cpp)
target_include_directories(vdr_launcher PUBLIC include)
target_link_libraries(vdr_launcher PUBLIC vdr_link PRIVATE vdr_core vdr_yaml vdr_cli CLI11::CLI11 nlohmann_json::nlohmann_json)
# ${VDR_DEPLOY} when neither --deploy-dir nor $VDR_DEPLOY is given.
target_compile_definitions(vdr_launcher PRIVATE VDR_LAUNCHER_DEFAULT_DEPLOY_DIR="${VDR_SOURCE_DIR}/deploy")

add_executable(vdr_launch src/main.cpp)
target_link_libraries(vdr_launch PRIVATE vdr_launcher)
set_target_properties(vdr_launch PROPERTIES OUTPUT_NAME vdr-launch)
# Relative programs are looked up beside vdr-launch: it goes where the services go.
if(NOT CMAKE_RUNTIME_OUTPUT_DIRECTORY)
  set_target_properties(vdr_launch PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()
