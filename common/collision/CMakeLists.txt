# Collision detection (paper, section 3): FCL broad phase over the hand links and the
# objects, exact narrow phase for fingertip spheres (primitives and meshes), FCL for the rest.
# Pure library: no DDS; file I/O only when a scene is built (meshes) or a mesh is written.
add_library(vdr_collision STATIC
  src/collision_scene.cpp
  src/convex_hull.cpp
  src/geometry.cpp
  src/mesh.cpp
  src/mesh_io.cpp
  src/object_placement.cpp
  src/point_query.cpp
  src/signed_distance.cpp
  src/tessellation.cpp)
target_include_directories(vdr_collision PUBLIC include)
# fcl is public: geometry.hpp hands out the FCL geometry of a shape.
target_link_libraries(vdr_collision PUBLIC vdr_model vdr_kinematics Eigen3::Eigen fcl PRIVATE vdr_core assimp::assimp Qhull::qhull_r)
