vdr_add_pipeline_service(grasp LIBRARY conversions.cpp world.cpp checkpoint.cpp publication.cpp
                         LIBS vdr_grasp vdr_scene vdr_model nlohmann_json::nlohmann_json)
