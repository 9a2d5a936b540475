# Generates C++ types and PubSubTypes (and TypeObjects with
# VDR_TYPE_INTROSPECTION) from the IDL at build time, into the build tree, as
# one library: vdr_idl. Nothing generated is committed.
# One fastddsgen run for all files: fastddsgen also regenerates every included
# file, so per-file runs in parallel would overwrite each other's output.
set(VDR_IDL_FILES common glove hand contact force grasp robot)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/vdr_idl)
file(MAKE_DIRECTORY ${gen_dir})

set(idl_paths)
set(gen_outputs)
set(gen_sources)
foreach(name IN LISTS VDR_IDL_FILES)
  list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
  set(suffixes "" PubSubTypes)
  if(VDR_TYPE_INTROSPECTION)
    list(APPEND suffixes TypeObject)
  endif()
  foreach(suffix IN LISTS suffixes)
    list(APPEND gen_outputs ${gen_dir}/${name}${suffix}.cxx ${gen_dir}/${name}${suffix}.h)
    list(APPEND gen_sources ${gen_dir}/${name}${suffix}.cxx)
  endforeach()
endforeach()

add_custom_command(
  OUTPUT ${gen_outputs}
  COMMAND ${CMAKE_COMMAND} -DFASTDDSGEN=${FASTDDSGEN} -DOUT_DIR=${gen_dir}
          -DTYPEOBJECT=${VDR_TYPE_INTROSPECTION}
          -DINCLUDE_DIR=${CMAKE_CURRENT_SOURCE_DIR} "-DIDL_FILES=${idl_paths}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/generate.cmake
  DEPENDS ${idl_paths} ${CMAKE_CURRENT_SOURCE_DIR}/generate.cmake
  COMMENT "fastddsgen: ${VDR_IDL_FILES}"
  VERBATIM)

add_library(vdr_idl STATIC ${gen_sources})
target_include_directories(vdr_idl SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(vdr_idl PUBLIC fastrtps fastcdr)
if(VDR_TYPE_INTROSPECTION)
  target_compile_definitions(vdr_idl PUBLIC VDR_TYPE_INTROSPECTION=1)
endif()
set_target_properties(vdr_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
vdr_relax_warnings(vdr_idl)
