# viz_browser_test: the vdr-viz page in a real browser. viz_browser_test.mjs starts the
# section 7.2 grasp deployment with vdr-viz (deploy/deployments/viz.yaml) on a DDS domain of its own,
# opens the page in headless Chromium and checks that the fingertips turn red and the grasp
# status reads "grasped", then "released". Needs node, /usr/bin/chromium and the npm packages
# of this folder and of services/viz/web (`npm ci --prefix tests/integration/viz_browser`,
# `npm ci --prefix services/viz/web`); the script names whatever is missing. Screenshots and
# logs: <build>/tests/integration/viz_browser/artifacts/.
find_program(VDR_NODE_EXECUTABLE NAMES node nodejs)
if(NOT VDR_NODE_EXECUTABLE)
  message(STATUS "node not found: viz_browser_test will fail until nodejs is installed")
  set(VDR_NODE_EXECUTABLE node)
endif()

# The DDS domain: 196 (cmake/VdrTestDomains.cmake), unless the build is configured with another
# (-DVDR_VIZ_BROWSER_TEST_DOMAIN=N), for checkouts on one machine whose runs would meet.
vdr_test_domains(viz_browser_test FIRST viz_browser_domain)
add_test(NAME viz_browser_test
         COMMAND ${VDR_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/viz_browser_test.mjs
                 --bin-dir ${CMAKE_BINARY_DIR}/bin
                 --domain ${viz_browser_domain}
                 --out-dir ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
# One headless Chromium at a time: its software WebGL takes a core of the machine's two.
set_tests_properties(viz_browser_test PROPERTIES LABELS integration TIMEOUT 180 RESOURCE_LOCK vdr_chromium)

# viz_ghost_test: the predictive display. viz_ghost_test.mjs starts the VE on the ground with
# vdr-viz and vdr-robot in space (viz_robot.yaml) across a link of a fixed one-way delay, opens
# the page and checks that the robot's translucent ghost lags the VE hand by the round trip and
# that the robot's card reads it: with 0.5 s each way on the first domain of its range, with
# 0.25 s on the second (viz_ghost_test_short), so that the lag is seen to follow the link.
vdr_test_domains(viz_ghost_test FIRST viz_ghost_domain)
math(EXPR viz_ghost_short_domain "${viz_ghost_domain} + 1")
foreach(run "viz_ghost_test;0.5;${viz_ghost_domain}" "viz_ghost_test_short;0.25;${viz_ghost_short_domain}")
  list(GET run 0 name)
  list(GET run 1 delay)
  list(GET run 2 domain)
  add_test(NAME ${name}
           COMMAND ${VDR_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/viz_ghost_test.mjs
                   --bin-dir ${CMAKE_BINARY_DIR}/bin
                   --domain ${domain}
                   --one-way-delay-s ${delay}
                   --out-dir ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name})
  set_tests_properties(${name} PROPERTIES LABELS integration TIMEOUT 200 RESOURCE_LOCK vdr_chromium)
endforeach()

# The page's modules that need no browser (Foxglove client, frame tree, force plot), under
# node's test runner.
add_test(NAME viz_web_modules_test
         COMMAND ${VDR_NODE_EXECUTABLE} --test ${CMAKE_CURRENT_SOURCE_DIR}/web_modules_test.mjs)
set_tests_properties(viz_web_modules_test PROPERTIES LABELS unit TIMEOUT 60)

# The programs the test starts (all built as part of ALL): `cmake --build <dir> --target
# viz_browser_test_programs` builds just those.
add_custom_target(viz_browser_test_programs)
foreach(program vdr_launch svc_viz svc_glove svc_kinematics svc_collision svc_force svc_grasp
                svc_monitor svc_robot)
  if(TARGET ${program})
    add_dependencies(viz_browser_test_programs ${program})
  else()
    message(STATUS "viz_browser_test: target ${program} is not defined; the test will report it missing")
  endif()
endforeach()
