# bench_collision: time per collision cycle (update + find_contacts) for the
# whole hand against a primitive cylinder, a 10 496-triangle mesh and a scene of
# 100 objects, each with the broad phase and by brute force, in one run; and the
# collision service's whole cycle (HandState in, ContactSet serialized) with 1
# and 100 objects on the table.
add_executable(bench_collision bench_collision.cpp)
target_link_libraries(bench_collision PRIVATE vdr_collision vdr_kinematics vdr_collision_conversions
                                              vdr_kinematics_conversions benchmark::benchmark)
target_compile_definitions(bench_collision PRIVATE VDR_MODELS_DIR="${VDR_MODELS_DIR}")
# The fixtures it shares with the collision tests (fixtures.hpp: object models, the section 7.2
# cylinder's pose, a temporary directory).
target_include_directories(bench_collision PRIVATE ${VDR_SOURCE_DIR}/tests/unit/collision)
