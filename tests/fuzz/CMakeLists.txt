# libFuzzer harnesses, one program per parser of outside input (docs/reliability.md, "Fuzzing").
# Two roles:
# - in the fuzz tree (preset "fuzz": clang++, VDR_FUZZ=ON) this builds the harnesses, each linked
#   with only the library (or the few sources) it exercises;
# - in the main build it registers the ctest tests that build that tree (run.sh --build-only) and
#   run each harness briefly, after replaying its regression inputs.
# The list of targets; run.sh has the same list (checked below when the main build is configured).
set(VDR_FUZZ_TARGETS urdf hand_yaml scene force_params grasp_params deployment glove_datagram
                     glove_csv glove_yaml link qos viz_http viz_ws)

if(VDR_FUZZ)
  set(src ${VDR_SOURCE_DIR})
  # Only the sources the harnesses reach, not the project's libraries whole (grasp, launcher and
  # glove hold much that no parser uses): the fuzz tree's build time counts in the test suite.
  # vdr_fuzz_library(<name> SOURCES ... INCLUDES ... [LIBS ...]): static library fz_<name>;
  # INCLUDES and LIBS are public.
  function(vdr_fuzz_library name)
    cmake_parse_arguments(ARG "" "" "SOURCES;INCLUDES;LIBS" ${ARGN})
    add_library(fz_${name} STATIC ${ARG_SOURCES})
    target_include_directories(fz_${name} PUBLIC ${ARG_INCLUDES})
    target_link_libraries(fz_${name} PUBLIC ${ARG_LIBS})
  endfunction()
  vdr_fuzz_library(core SOURCES ${src}/common/core/src/segment.cpp
                   INCLUDES ${src}/common/core/include)
  vdr_fuzz_library(yaml SOURCES ${src}/common/yaml/src/yaml.cpp
                   INCLUDES ${src}/common/yaml/include LIBS yaml-cpp Eigen3::Eigen)
  vdr_fuzz_library(link SOURCES ${src}/common/link/src/link.cpp
                   INCLUDES ${src}/common/link/include LIBS fz_core)
  vdr_fuzz_library(glove
    SOURCES ${src}/common/glove/src/calibration.cpp ${src}/common/glove/src/datagram.cpp
            ${src}/common/glove/src/glove_model.cpp ${src}/common/glove/src/mapping.cpp
            ${src}/common/glove/src/pose.cpp ${src}/common/glove/src/reject.cpp
            ${src}/common/glove/src/replay_source.cpp ${src}/common/glove/src/scenario_yaml.cpp
            ${src}/common/glove/src/scenario_source.cpp ${src}/common/glove/src/operator_source.cpp
            ${src}/common/glove/src/profile.cpp
    INCLUDES ${src}/common/glove/include ${src}/common/glove/src ${src}/common/cli/include
    LIBS fz_yaml fz_core)

  # vdr_add_fuzzer(<target> [SOURCES ...] [LIBS ...] [INCLUDES ...]): program fuzz_<target> from
  # fuzz_<target>.cpp.
  function(vdr_add_fuzzer name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;INCLUDES" ${ARGN})
    add_executable(fuzz_${name} fuzz_${name}.cpp ${ARG_SOURCES})
    target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
    target_include_directories(fuzz_${name} PRIVATE ${ARG_INCLUDES})
    target_compile_definitions(fuzz_${name} PRIVATE VDR_SOURCE_DIR="${VDR_SOURCE_DIR}")
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endfunction()

  set(viz ${src}/services/viz)
  vdr_add_fuzzer(urdf SOURCES ${src}/common/model/src/model.cpp ${src}/common/model/src/urdf_loader.cpp
                         ${src}/common/model/src/package_path.cpp
                 INCLUDES ${src}/common/model/include LIBS Eigen3::Eigen vdr_urdfdom ${VDR_TINYXML_LIBRARY})
  vdr_add_fuzzer(hand_yaml
                 SOURCES ${src}/common/model/src/model.cpp ${src}/common/model/src/urdf_loader.cpp
                         ${src}/common/model/src/package_path.cpp
                         ${src}/common/model/src/hand_description.cpp
                 INCLUDES ${src}/common/model/include
                 LIBS fz_yaml Eigen3::Eigen vdr_urdfdom ${VDR_TINYXML_LIBRARY})
  vdr_add_fuzzer(scene SOURCES ${src}/common/scene/src/scene.cpp
                 INCLUDES ${src}/common/scene/include LIBS fz_yaml fz_core)
  vdr_add_fuzzer(force_params SOURCES ${src}/common/force/src/parameters.cpp
                 INCLUDES ${src}/common/force/include LIBS fz_yaml fz_core)
  vdr_add_fuzzer(grasp_params SOURCES ${src}/common/grasp/src/parameters.cpp
                 INCLUDES ${src}/common/grasp/include LIBS fz_yaml fz_core)
  vdr_add_fuzzer(deployment
                 SOURCES ${src}/deploy/launcher/src/deployment.cpp ${src}/deploy/launcher/src/expand.cpp
                         ${src}/deploy/launcher/src/restart.cpp
                 INCLUDES ${src}/deploy/launcher/include LIBS fz_link fz_yaml fz_core)
  vdr_add_fuzzer(glove_datagram LIBS fz_glove)
  vdr_add_fuzzer(glove_csv LIBS fz_glove)
  vdr_add_fuzzer(glove_yaml LIBS fz_glove)
  vdr_add_fuzzer(link LIBS fz_link)
  # The check alone, not the DDS layer (which needs the generated IDL types).
  vdr_add_fuzzer(qos SOURCES ${src}/common/dds/src/profiles_file.cpp
                 INCLUDES ${src}/common/dds/include ${src}/common/link/include
                          ${src}/common/topics/include
                 LIBS fastrtps fastcdr)
  # The request and message handling of vdr_viz without its DDS side.
  vdr_add_fuzzer(viz_http SOURCES ${viz}/src/static_files.cpp INCLUDES ${viz}/include
                 LIBS Boost::headers)
  vdr_add_fuzzer(viz_ws SOURCES ${viz}/src/protocol.cpp ${viz}/src/hub.cpp
                 INCLUDES ${viz}/include LIBS nlohmann_json::nlohmann_json)
  return()
endif()

set(VDR_FUZZ_TEST_SECONDS 10 CACHE STRING "Seconds each fuzz_<target> test fuzzes its harness")
set(run ${CMAKE_CURRENT_SOURCE_DIR}/run.sh)
execute_process(COMMAND ${run} --list OUTPUT_VARIABLE listed OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REPLACE "\n" ";" listed "${listed}")
if(NOT listed STREQUAL VDR_FUZZ_TARGETS)
  message(FATAL_ERROR "tests/fuzz: run.sh lists the targets '${listed}', CMakeLists.txt "
                      "'${VDR_FUZZ_TARGETS}': keep the two lists the same")
endif()
# Building the clang tree takes both cores for a while: alone, before the runs.
add_test(NAME fuzz_build COMMAND ${run} --build-only)
set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP vdr_fuzz_tree RUN_SERIAL TRUE
                                           TIMEOUT 1200 LABELS fuzz)
foreach(target IN LISTS VDR_FUZZ_TARGETS)
  add_test(NAME fuzz_${target} COMMAND ${run} --no-build ${target} ${VDR_FUZZ_TEST_SECONDS})
  # One fuzzer at a time (each takes a core); other tests may run beside it.
  set_tests_properties(fuzz_${target} PROPERTIES FIXTURES_REQUIRED vdr_fuzz_tree
                                                 RESOURCE_LOCK vdr_fuzz_core TIMEOUT 300
                                                 LABELS fuzz)
endforeach()
