# vdr_yaml: the one strict YAML reader. Every file the project reads (scenes,
# force and grasp parameters, glove files, deployments) goes through it, so
# that every problem reads "<file>:<line>:<col>: <key path>: <problem>".
add_library(vdr_yaml STATIC src/yaml.cpp)
target_include_directories(vdr_yaml PUBLIC include)
target_link_libraries(vdr_yaml PUBLIC yaml-cpp Eigen3::Eigen)
