# Google Benchmark programs, one folder per library; built when
# VDR_BUILD_BENCHMARKS is on (that option also finds benchmark::benchmark).
if(NOT VDR_BUILD_BENCHMARKS)
  return()
endif()
vdr_add_subdirectories()
