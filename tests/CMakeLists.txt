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
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/${level} ${CMAKE_CURRENT_SOURCE_DIR}/${level}/*)
  list(SORT children)
  foreach(child IN LISTS children)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${level}/${child}/CMakeLists.txt)
      add_subdirectory(${level}/${child})
    endif()
  endforeach()
endforeach()
