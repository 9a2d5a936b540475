# vdr-record and vdr-replay: every topic of a domain to an MCAP file and back
# (docs/recording.md). vdr_recording holds what both share: the topic table
# and the omgidl schemas, i.e. idl/*.idl embedded at configure time.
set(idl_entries "")
foreach(name IN ITEMS common glove hand contact force grasp robot)
  set(idl_file ${VDR_SOURCE_DIR}/idl/${name}.idl)
  file(READ ${idl_file} idl_text)
  string(APPEND idl_entries "    {\"${name}.idl\", R\"vdridl(${idl_text})vdridl\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${idl_file})
endforeach()
configure_file(src/idl_texts.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/idl_texts.cpp @ONLY)

add_library(vdr_recording STATIC src/recording.cpp ${CMAKE_CURRENT_BINARY_DIR}/idl_texts.cpp)
target_include_directories(vdr_recording PUBLIC include)
target_link_libraries(vdr_recording PUBLIC vdr_dds vdr_mcap vdr_service)

add_executable(svc_record record_main.cpp)
set_target_properties(svc_record PROPERTIES OUTPUT_NAME vdr-record)
target_link_libraries(svc_record PRIVATE vdr_recording vdr_service)

add_executable(svc_replay replay_main.cpp)
set_target_properties(svc_replay PROPERTIES OUTPUT_NAME vdr-replay)
target_link_libraries(svc_replay PRIVATE vdr_recording vdr_service)
