# egonav_bench_sim: render and encode speed of the synthetic walk generator (core/sim).
add_executable(egonav_bench_sim ${CMAKE_CURRENT_LIST_DIR}/bench_sim.cpp)
target_link_libraries(egonav_bench_sim PRIVATE egonav_sim CLI11::CLI11)
