# vdr_add_pipeline_service(<name> LIBRARY <sources...> LIBS <libs...>): a
# pipeline service in services/<name>/ —
#   vdr_<name>_conversions: its IDL <-> library conversions and the logic it
#     drives (LIBRARY sources), a library of its own so that unit tests reach
#     it (tests/unit/services); included as "<name>/conversions.hpp";
#   vdr_<name>_service: service.cpp, its run(), for its process and vdr-compose;
#   vdr-<name>: main.cpp, the process.
function(vdr_add_pipeline_service name)
  cmake_parse_arguments(ARG "" "" "LIBRARY;LIBS" ${ARGN})
  add_library(vdr_${name}_conversions STATIC ${ARG_LIBRARY})
  target_include_directories(vdr_${name}_conversions PUBLIC ${VDR_SOURCE_DIR}/services)
  target_link_libraries(vdr_${name}_conversions PUBLIC vdr_service ${ARG_LIBS})
  add_library(vdr_${name}_service STATIC service.cpp)
  target_link_libraries(vdr_${name}_service PUBLIC vdr_${name}_conversions)
  target_compile_definitions(vdr_${name}_service PRIVATE VDR_SOURCE_DIR="${VDR_SOURCE_DIR}")
  add_executable(svc_${name} main.cpp)
  set_target_properties(svc_${name} PROPERTIES OUTPUT_NAME vdr-${name})
  target_link_libraries(svc_${name} PRIVATE vdr_${name}_service)
endfunction()

# Each subdirectory is one program (a service or a tool).
vdr_add_subdirectories()
