vdr_add_pipeline_service(glove LIBRARY conversions.cpp progress.cpp LIBS vdr_glove vdr_model)
