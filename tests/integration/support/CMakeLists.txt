add_library(vdr_test_support STATIC csv.cpp netns.cpp process.cpp)
target_include_directories(vdr_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
