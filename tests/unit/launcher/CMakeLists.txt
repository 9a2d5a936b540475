# The library in-process: deployment files, ${VAR} expansion, process helpers, state.json.
vdr_add_unit_test(vdr_launcher_tests
  SOURCES test_deployment.cpp test_hosts.cpp test_process.cpp test_restart.cpp test_state.cpp
          test_systemd.cpp
  LIBS vdr_launcher nlohmann_json::nlohmann_json)

# The real vdr-launch program on deployments of /bin/sh scripts.
vdr_add_unit_test(vdr_launch_program_tests
  SOURCES test_vdr_launch.cpp
  LIBS vdr_launcher nlohmann_json::nlohmann_json)
target_compile_definitions(vdr_launch_program_tests PRIVATE VDR_LAUNCH_EXE="$<TARGET_FILE:vdr_launch>")
add_dependencies(vdr_launch_program_tests vdr_launch)
