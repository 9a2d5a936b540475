# vdr_urdfdom for console_bridge: the test checks what reaches the console.
vdr_add_unit_test(test_model SOURCES test_model.cpp test_hand_description.cpp
                  LIBS vdr_model vdr_urdfdom)
target_compile_definitions(test_model PRIVATE VDR_MODELS_DIR="${VDR_MODELS_DIR}")
