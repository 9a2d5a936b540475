vdr_add_pipeline_service(force LIBRARY conversions.cpp LIBS vdr_force vdr_model)
