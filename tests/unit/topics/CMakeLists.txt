# The topic list (vdr_topics), its type names against the generated IDL types.
vdr_add_unit_test(topics_test SOURCES topics_test.cpp LIBS vdr_topics vdr_idl)
