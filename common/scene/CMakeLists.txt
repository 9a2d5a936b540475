add_library(vdr_scene STATIC src/scene.cpp)
target_include_directories(vdr_scene PUBLIC include)
target_link_libraries(vdr_scene PUBLIC Eigen3::Eigen PRIVATE vdr_core vdr_yaml)
