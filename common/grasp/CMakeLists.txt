# Stable grasping conditions (paper, section 5), the grasp cycle (section 6)
# and the object's parent frame. Pure library: no DDS, no I/O outside
# load_parameters(). The wrench-space hull comes from Qhull (Debian package
# libqhull-dev, reentrant C API).
add_library(vdr_grasp STATIC
  src/conditions.cpp
  src/grasp_controller.cpp
  src/lp.cpp
  src/object_frame.cpp
  src/parameters.cpp
  src/stability.cpp
  src/types.cpp
  src/wrench_space.cpp)
target_include_directories(vdr_grasp PUBLIC include)
target_link_libraries(vdr_grasp PUBLIC vdr_core Eigen3::Eigen PRIVATE vdr_yaml Qhull::qhull_r)
