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
set_tests_properties(viz_browser_test PROPERTIES LABELS integration TIMEOUT 180)

# The page's modules that need no browser (Foxglove client, frame tree, force plot), under
# node's test runner.
add_test(NAME viz_web_modules_test
         COMMAND ${VDR_NODE_EXECUTABLE} --test ${CMAKE_CURRENT_SOURCE_DIR}/web_modules_test.mjs)
set_tests_properties(viz_web_modules_test PROPERTIES LABELS unit TIMEOUT 60)

# The programs the test starts (all built as part of ALL): `cmake --build <dir> --target
# viz_browser_test_programs` builds just those.
add_custom_target(viz_browser_test_programs)
foreach(program vdr_launch svc_viz svc_glove svc_kinematics svc_collision svc_force svc_grasp
                svc_monitor)
  if(TARGET ${program})
    add_dependencies(viz_browser_test_programs ${program})
  else()
    message(STATUS "viz_browser_test: target ${program} is not defined; the test will report it missing")
  endif()
endforeach()
