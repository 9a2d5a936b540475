# A short sweep of the space-link experiment through the real programs: vdr-experiment runs
# deploy/deployments/ve-in-space.yaml and local.yaml with vdr-launch at one-way delays of 0 and 0.5 s,
# one repeat, on DDS domains of its own (cmake/VdrTestDomains.cmake). One test case of about 80 s (four runs of 17-22 s); its
# own timeout, longer than vdr_add_unit_test's 120 s, leaves room for a loaded machine.
# vdr_experiment_test(<name> [LIBS ...]): program <name> from <name>.cpp, which runs vdr-experiment
# (VDR_EXPERIMENT) with the programs it starts (VDR_BIN_DIR) on the DDS domains of row <name>.
function(vdr_experiment_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE vdr_test_support ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    VDR_EXPERIMENT="$<TARGET_FILE:vdr_experiment>" VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  vdr_test_domains(${name} TARGET ${name} DEFINE VDR_TEST_DOMAIN_BASE)
  add_dependencies(${name} vdr_experiment vdr_launch svc_glove svc_kinematics svc_collision
                   svc_force svc_grasp svc_monitor svc_robot)
endfunction()

vdr_experiment_test(experiment_sweep_test)
add_test(NAME ExperimentShortSweep.VeInSpaceOvershootGrowsWithDelayLocalDoesNot
         COMMAND experiment_sweep_test)
set_tests_properties(ExperimentShortSweep.VeInSpaceOvershootGrowsWithDelayLocalDoesNot PROPERTIES
  LABELS integration TIMEOUT 300)

# The chaos sweep, short: vdr-experiment --chaos 2 runs ve-in-space once at no delay (one run of about
# 18 s, two SIGKILLs of random stages), on a DDS domain of its own; and the chaos options' refusals
# (a few seconds). Timeout as the sweep's.
vdr_experiment_test(experiment_chaos_test LIBS vdr_launcher)
add_test(NAME ExperimentChaosSweep.TwoKillsPerRunAreSurvivedWithTheSameOutcome
         COMMAND experiment_chaos_test
                 --gtest_filter=ExperimentChaosSweep.TwoKillsPerRunAreSurvivedWithTheSameOutcome)
set_tests_properties(ExperimentChaosSweep.TwoKillsPerRunAreSurvivedWithTheSameOutcome PROPERTIES
  LABELS integration TIMEOUT 300)
add_test(NAME ExperimentChaosOptions.BadValuesAreRefusedNamingTheOption
         COMMAND experiment_chaos_test
                 --gtest_filter=ExperimentChaosOptions.BadValuesAreRefusedNamingTheOption)
set_tests_properties(ExperimentChaosOptions.BadValuesAreRefusedNamingTheOption PROPERTIES
  LABELS integration TIMEOUT 120)
