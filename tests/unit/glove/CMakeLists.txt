vdr_add_unit_test(vdr_glove_unit_tests
  SOURCES
    test_calibration_mapping.cpp
    test_replay_source.cpp
    test_scenario_source.cpp
    test_datagram.cpp
    test_udp_source.cpp
    test_examples.cpp
    test_operator_source.cpp
  LIBS vdr_glove)

# The example configuration against the real hand model, once that exists.
if(TARGET vdr_model)
  vdr_add_unit_test(vdr_glove_model_tests
    SOURCES test_examples_urdf.cpp
    LIBS vdr_glove vdr_model)
endif()
