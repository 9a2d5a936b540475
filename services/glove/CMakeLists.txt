vdr_add_pipeline_service(glove LIBRARY conversions.cpp LIBS vdr_glove)
