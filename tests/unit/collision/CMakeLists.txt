# Generator of the committed test meshes (deploy/models/meshes/); also linked
# into the tests, which check the committed files against it.
add_library(vdr_collision_test_meshes STATIC test_meshes.cpp)
target_link_libraries(vdr_collision_test_meshes PUBLIC vdr_collision)
add_executable(vdr_make_test_meshes make_test_meshes.cpp)
target_link_libraries(vdr_make_test_meshes PRIVATE vdr_collision_test_meshes)

vdr_add_unit_test(test_collision
  SOURCES test_point_query.cpp test_fcl_reference.cpp test_mesh.cpp test_open_mesh.cpp test_scene.cpp
  LIBS vdr_collision vdr_collision_test_meshes vdr_kinematics)
# Its own binary: it replaces the global operator new to count allocations.
vdr_add_unit_test(test_collision_no_allocation
  SOURCES test_no_allocation.cpp
  LIBS vdr_collision vdr_kinematics vdr_counting_new)
