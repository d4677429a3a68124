# egonav_bench_video: seek latency and index speed of video files.
add_executable(egonav_bench_video ${CMAKE_CURRENT_LIST_DIR}/bench_video.cpp)
target_link_libraries(egonav_bench_video PRIVATE egonav_video CLI11::CLI11)
