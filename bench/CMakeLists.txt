# Benchmarks: CLIs under bench/ that print figures. Each area adds its own
# bench/<area>.cmake fragment.
file(GLOB EGONAV_BENCH_FRAGMENTS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(fragment ${EGONAV_BENCH_FRAGMENTS})
  include(${fragment})
endforeach()
