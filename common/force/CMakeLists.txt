# Virtual contact force (paper, section 4) and friction angle / friction cone
# (section 5). Pure library: no DDS, no I/O outside load_parameters().
add_library(vdr_force STATIC
  src/deformation.cpp
  src/force_model.cpp
  src/friction.cpp
  src/parameters.cpp
  src/stamp_guard.cpp)
target_include_directories(vdr_force PUBLIC include)
target_link_libraries(vdr_force PUBLIC Eigen3::Eigen PRIVATE vdr_core vdr_yaml)
