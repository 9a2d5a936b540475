# vdr_config: strict reading of parameter files (YAML) with errors that name
# the file, the line and the key; shared by the force and grasp parameters.
add_library(vdr_config STATIC src/keys.cpp)
target_include_directories(vdr_config PUBLIC include)
target_link_libraries(vdr_config PUBLIC yaml-cpp Eigen3::Eigen)
