# egonav_bench_vo: decode + VO speed on a video (and relative-pose AUC on image
# pairs with --relpose).
add_executable(egonav_bench_vo ${CMAKE_CURRENT_LIST_DIR}/bench_vo.cpp)
target_link_libraries(egonav_bench_vo PRIVATE egonav_vo egonav_video CLI11::CLI11)
