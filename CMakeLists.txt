cmake_minimum_required(VERSION 3.25)
project(vdr_grasp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(VDR_BUILD_TESTS "Build the unit, integration and validation tests" ON)
option(VDR_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(VDR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# ON (with clang++, preset "fuzz"): only the libFuzzer harnesses of tests/fuzz and the libraries
# they need, instrumented for libFuzzer, ASan and UBSan; no services, tests or benchmarks.
option(VDR_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang++ only)" OFF)
# OFF (default): types go on the wire by name only, as Cyclone DDS and other
# vendors expect. ON: every participant also announces XTypes TypeInformation
# and TypeObjects, for dynamic-type tools; Cyclone DDS 0.10 then refuses every
# endpoint. docs/topics.md, "Type registration".
option(VDR_TYPE_INTROSPECTION "Generate and announce XTypes TypeObjects (breaks Cyclone DDS interop)" OFF)

# ccache, when the machine has it, makes rebuilds of several checkouts cheap.
find_program(VDR_CCACHE ccache)
if(VDR_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${VDR_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(VdrWarnings)
include(VdrDependencies)
include(VdrSubdirectories)

# Every program lands in one folder, where the launcher looks for services.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

set(VDR_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(VDR_MODELS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/deploy/models)

if(VDR_BUILD_TESTS)
  enable_testing()
endif()

if(VDR_FUZZ)
  # The harnesses compile the sources they exercise themselves (tests/fuzz/CMakeLists.txt): a
  # fresh fuzz tree builds in a few minutes on two cores.
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(deploy)
add_subdirectory(benchmarks)
if(VDR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
