# Cross-vendor interop: Eclipse Cyclone DDS (Debian's cyclonedds-dev 0.10) reads
# and writes our topics with C types that Cyclone's own idlc generates from
# idl/*.idl into the build tree. cyclone-probe is the Cyclone endpoint (its C
# API only, no Fast DDS; topic names from vdr_topics); cyclone_interop_test runs it against the real
# services, on DDS domains of its own (one per test case; cmake/VdrTestDomains.cmake).
enable_language(C)  # idlc writes C
find_package(CycloneDDS REQUIRED CONFIG)
find_program(VDR_CYCLONE_IDLC idlc REQUIRED)

set(cyclone_idl_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone_idl)
set(cyclone_idl_sources)
foreach(name common glove hand contact force grasp)
  set(idl ${VDR_SOURCE_DIR}/idl/${name}.idl)
  add_custom_command(
    OUTPUT ${cyclone_idl_dir}/${name}.c ${cyclone_idl_dir}/${name}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_idl_dir}
    COMMAND ${VDR_CYCLONE_IDLC} -I ${VDR_SOURCE_DIR}/idl -o ${cyclone_idl_dir} ${idl}
    DEPENDS ${idl} ${VDR_SOURCE_DIR}/idl/common.idl
    COMMENT "Cyclone idlc ${name}.idl"
    VERBATIM)
  list(APPEND cyclone_idl_sources ${cyclone_idl_dir}/${name}.c)
endforeach()
add_library(vdr_cyclone_idl STATIC ${cyclone_idl_sources})
target_include_directories(vdr_cyclone_idl PUBLIC ${cyclone_idl_dir})
target_link_libraries(vdr_cyclone_idl PUBLIC CycloneDDS::ddsc)

add_executable(cyclone_probe cyclone_probe.cpp)
set_target_properties(cyclone_probe PROPERTIES OUTPUT_NAME cyclone-probe)
target_link_libraries(cyclone_probe PRIVATE vdr_cyclone_idl vdr_topics CLI11::CLI11)

vdr_add_unit_test(cyclone_interop_test SOURCES cyclone_interop_test.cpp
                  LIBS vdr_test_support vdr_dds vdr_idl vdr_launcher vdr_glove LABEL integration)
vdr_test_domains(cyclone_interop_test TARGET cyclone_interop_test)
target_compile_definitions(cyclone_interop_test PRIVATE
  VDR_LAUNCH="$<TARGET_FILE:vdr_launch>" VDR_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  VDR_CYCLONE_PROBE="$<TARGET_FILE:cyclone_probe>")
add_dependencies(cyclone_interop_test cyclone_probe vdr_launch svc_glove svc_kinematics
                 svc_collision svc_force svc_grasp)
