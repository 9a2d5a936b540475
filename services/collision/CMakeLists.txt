vdr_add_pipeline_service(collision LIBRARY conversions.cpp bodies.cpp LIBS vdr_collision vdr_scene vdr_model vdr_kinematics)
