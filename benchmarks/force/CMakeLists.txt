# bench_force: the force model's update per cycle, the three fingertip
# contacts of the section 7.2 side grasp, and no contact.
add_executable(bench_force bench_force.cpp)
target_link_libraries(bench_force PRIVATE vdr_force benchmark::benchmark)
