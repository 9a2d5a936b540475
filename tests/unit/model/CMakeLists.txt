# vdr_urdfdom for console_bridge: the test checks what reaches the console.
vdr_add_unit_test(test_model SOURCES test_model.cpp test_hand_description.cpp
                  LIBS vdr_model vdr_urdfdom)
target_compile_definitions(test_model PRIVATE VDR_MODELS_DIR="${VDR_MODELS_DIR}")

# The four-finger hand's committed meshes are what its generator writes, byte for byte
# (deploy/models/vdr_four_finger_description/scripts/make_meshes.py, Python 3 standard library).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME four_finger_meshes_match_the_script
         COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE}
                 -DPACKAGE=${VDR_MODELS_DIR}/vdr_four_finger_description
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/four_finger_meshes
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/four_finger_meshes_test.cmake)
set_tests_properties(four_finger_meshes_match_the_script PROPERTIES LABELS unit TIMEOUT 60)
