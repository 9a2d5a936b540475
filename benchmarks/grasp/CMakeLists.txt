# bench_grasp: the grasp controller's cycle with no contact and with the three
# or four contacts of a stable side grasp, the wrench-space hull rebuilt every
# cycle (the path before hull reuse) and reused, in one run; and the hull alone.
add_executable(bench_grasp bench_grasp.cpp)
target_link_libraries(bench_grasp PRIVATE vdr_grasp benchmark::benchmark)
