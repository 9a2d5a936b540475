include(GoogleTest)
include(VdrTestDomains)

# vdr_add_unit_test(<name> SOURCES ... LIBS ... [LABEL unit|integration|validation]):
# a GoogleTest binary, one ctest per test case.
function(vdr_add_unit_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE VDR_MODELS_DIR="${VDR_MODELS_DIR}"
                                             VDR_SOURCE_DIR="${VDR_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${ARG_LABEL} TIMEOUT 120)
endfunction()

foreach(level unit integration validation)
  vdr_add_subdirectories(${level})
endforeach()
# libFuzzer harnesses: built in their own clang tree, run from here (tests/fuzz/CMakeLists.txt).
add_subdirectory(fuzz)
