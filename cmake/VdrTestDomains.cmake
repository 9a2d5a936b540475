# The DDS domains of the tests, from one table so that no two tests meet under `ctest -j` and a
# new test takes a range nobody uses. One row a range: <name> <first domain> <count>; the test
# uses first .. first + count - 1. Ranges must not overlap (checked when the build is configured).
# Kept clear of the table: the benchmarks' 105 (bench_pipeline's default) and 106
# (bench_collision), 107 (bench_discovery), and the deployments' own domains in deploy/deployments.
set(VDR_VIZ_BROWSER_TEST_DOMAIN 196 CACHE STRING
    "DDS domain of viz_browser_test (another one for checkouts on one machine whose runs would meet)")
set(VDR_TEST_DOMAIN_TABLE
  grasp_pipeline_test_composed 100 1
  grasp_pipeline_test_four_finger 102 3
  grasp_pipeline_test_secured 110 1
  security_test 111 5
  cyclone_interop_test 120 6
  dds_exit_budget_test 127 1
  mcap_record_test 130 3
  mcap_grasp_replay_test 133 2
  monitor_verbs_test 140 8
  dds_test 151 1
  service_skeleton_test 152 1
  pipeline_test 161 1
  glove_udp_test 162 1
  grasp_pipeline_test 171 3
  grasp_object_ownership_test 174 1
  link_test 181 6
  link_bypass_test 187 1
  link_qos_test 188 3
  viz_foxglove_test 191 1
  viz_backpressure_test 192 2
  viz_browser_test ${VDR_VIZ_BROWSER_TEST_DOMAIN} 1
  viz_security_test 197 1
  viz_ghost_test 198 2
  experiment_sweep_test 201 10
  command_source_test 211 1
  force_stamps_test 212 1
  experiment_chaos_test 213 1
  robot_pipeline_test 214 3
  robot_pipeline_test_gate 217 2
  grasp_fault_test 220 9
  grasp_two_hosts_test 229 1
  link_outage_test 230 1
  grasp_two_hosts_moon_test 231 1)

# Row `row` (0-based) of the table: sets <prefix>_name, <prefix>_first, <prefix>_last.
function(vdr_test_domain_row row prefix)
  math(EXPR at "${row} * 3")
  math(EXPR first_at "${at} + 1")
  math(EXPR count_at "${at} + 2")
  list(GET VDR_TEST_DOMAIN_TABLE ${at} name)
  list(GET VDR_TEST_DOMAIN_TABLE ${first_at} first)
  list(GET VDR_TEST_DOMAIN_TABLE ${count_at} count)
  if(NOT first MATCHES "^[0-9]+$" OR NOT count MATCHES "^[1-9][0-9]*$")
    message(FATAL_ERROR "VDR_TEST_DOMAIN_TABLE (cmake/VdrTestDomains.cmake): row ${name}: "
                        "'${first} ${count}' is not <first domain> <count>")
  endif()
  math(EXPR last "${first} + ${count} - 1")
  set(${prefix}_name ${name} PARENT_SCOPE)
  set(${prefix}_first ${first} PARENT_SCOPE)
  set(${prefix}_last ${last} PARENT_SCOPE)
endfunction()

# vdr_test_domains(<name> [TARGET <target>] [DEFINE <macro>] [FIRST <var>] [LOCK <var>]):
# the range of row <name>. TARGET: compiles <target> with <macro>=<first domain> (<macro>
# defaults to VDR_TEST_DOMAIN). FIRST: sets <var> to the first domain. LOCK: sets <var> to a
# RESOURCE_LOCK name of the range, for test cases of one program that share it.
function(vdr_test_domains name)
  cmake_parse_arguments(ARG "" "TARGET;DEFINE;FIRST;LOCK" "" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "vdr_test_domains(${name}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  list(FIND VDR_TEST_DOMAIN_TABLE ${name} at)
  math(EXPR row "${at} / 3")
  math(EXPR remainder "${at} % 3")
  if(at EQUAL -1 OR NOT remainder EQUAL 0)
    message(FATAL_ERROR "vdr_test_domains: no row '${name}' in VDR_TEST_DOMAIN_TABLE "
                        "(cmake/VdrTestDomains.cmake); add one with a free range")
  endif()
  vdr_test_domain_row(${row} range)
  if(ARG_TARGET)
    if(NOT ARG_DEFINE)
      set(ARG_DEFINE VDR_TEST_DOMAIN)
    endif()
    target_compile_definitions(${ARG_TARGET} PRIVATE ${ARG_DEFINE}=${range_first})
  endif()
  if(ARG_FIRST)
    set(${ARG_FIRST} ${range_first} PARENT_SCOPE)
  endif()
  if(ARG_LOCK)
    set(${ARG_LOCK} vdr_domains_${range_first}_${range_last} PARENT_SCOPE)
  endif()
endfunction()

# Every range within 0..232 (the DDS domain ids Fast DDS accepts), none overlapping another.
function(vdr_check_test_domains)
  list(LENGTH VDR_TEST_DOMAIN_TABLE length)
  math(EXPR rows "${length} / 3")
  math(EXPR last_row "${rows} - 1")
  foreach(i RANGE ${last_row})
    vdr_test_domain_row(${i} a)
    if(a_last GREATER 232)
      message(FATAL_ERROR "VDR_TEST_DOMAIN_TABLE: row ${a_name}: domains ${a_first}..${a_last} "
                          "go beyond 232, the largest DDS domain id")
    endif()
    if(i EQUAL last_row)
      break()
    endif()
    math(EXPR next "${i} + 1")
    foreach(j RANGE ${next} ${last_row})
      vdr_test_domain_row(${j} b)
      if(NOT (a_last LESS b_first OR b_last LESS a_first))
        message(FATAL_ERROR "VDR_TEST_DOMAIN_TABLE: ${a_name} (${a_first}..${a_last}) and "
                            "${b_name} (${b_first}..${b_last}) share DDS domains")
      endif()
    endforeach()
  endforeach()
endfunction()
vdr_check_test_domains()
