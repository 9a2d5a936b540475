vdr_add_pipeline_service(grasp LIBRARY conversions.cpp world.cpp LIBS vdr_grasp vdr_scene vdr_model)
