# vdr_counting_new: a global operator new that counts, for the tests that
# assert "no allocation per cycle". Linking it replaces operator new in that
# test binary only (it is pulled in by the call to allocation_count()).
add_library(vdr_counting_new STATIC counting_new.cpp)
target_include_directories(vdr_counting_new PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
