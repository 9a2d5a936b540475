# cmake -P script: runs fastddsgen once over all IDL files; prints its output
# and fails the build when it fails (fastddsgen itself can exit 0 on errors).
#
# With TYPEOBJECT, fastddsgen also writes <file>TypeObject.{h,cxx}, and every
# generated struct constructor then calls register<file>Types(), which looks up
# and re-adds every TypeObject of the file at each construction (fastddsgen 2.3
# has no once-guard): 6 us for a Vector3, 58 us for a Contact. The call is
# removed here; vdr_dds registers every file's TypeObjects once per process,
# before the first participant exists.
set(flags -cs -replace)
if(TYPEOBJECT)
  list(PREPEND flags -typeobject)
endif()
execute_process(
  COMMAND ${FASTDDSGEN} ${flags} -d ${OUT_DIR} -I ${INCLUDE_DIR} ${IDL_FILES}
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE out
  ERROR_VARIABLE out)
if(NOT rc EQUAL 0 OR out MATCHES "[Ee][Rr][Rr][Oo][Rr]")
  message(FATAL_ERROR "fastddsgen failed (${rc}):\n${out}")
endif()
if(TYPEOBJECT)
  foreach(idl IN LISTS IDL_FILES)
    get_filename_component(name ${idl} NAME_WE)
    set(cxx ${OUT_DIR}/${name}.cxx)
    file(READ ${cxx} text)
    string(REGEX REPLACE "\n[ \t]*// Just to register all known types\n[ \t]*register${name}Types\\(\\);"
                         "" stripped "${text}")
    if(stripped MATCHES "register${name}Types\\(\\);")
      message(FATAL_ERROR "${cxx}: a constructor still calls register${name}Types() "
                          "(fastddsgen's output changed form)")
    endif()
    file(WRITE ${cxx} "${stripped}")
  endforeach()
endif()
