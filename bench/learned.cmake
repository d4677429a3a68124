# egonav_bench_learned: SuperPoint and LightGlue speed on 2 threads (core/features/learned).
if(EGONAV_WITH_TORCH)
  add_executable(egonav_bench_learned ${CMAKE_CURRENT_LIST_DIR}/bench_learned.cpp)
  target_link_libraries(egonav_bench_learned PRIVATE egonav_features_learned CLI11::CLI11 ${OpenCV_LIBS})
  target_compile_definitions(egonav_bench_learned PRIVATE EGONAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
