vdr_add_pipeline_service(robot LIBRARY conversions.cpp LIBS vdr_robot vdr_model vdr_scene)
