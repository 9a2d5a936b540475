# Order statistics (median, percentiles), summaries and sequence-number
# checks shared by the monitor, the viewer, the glove, the experiment and the
# benchmarks. Pure library.
add_library(vdr_stats STATIC src/stats.cpp)
target_include_directories(vdr_stats PUBLIC include)
