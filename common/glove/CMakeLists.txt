add_library(vdr_glove STATIC
  src/calibration.cpp
  src/datagram.cpp
  src/glove_model.cpp
  src/mapping.cpp
  src/operator_source.cpp
  src/perception_inbox.cpp
  src/pose.cpp
  src/profile.cpp
  src/reject.cpp
  src/replay_source.cpp
  src/scenario_source.cpp
  src/scenario_yaml.cpp
  src/udp_source.cpp)
target_include_directories(vdr_glove PUBLIC include PRIVATE src)
target_link_libraries(vdr_glove PUBLIC vdr_core Eigen3::Eigen PRIVATE vdr_cli vdr_yaml vdr_stats Threads::Threads)
