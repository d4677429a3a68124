# egonav_tune_preset: relabel saved sessions with parameter grids and score them
# against simulator ground truth (preset tuning without re-running VO).
add_executable(egonav_tune_preset ${CMAKE_CURRENT_LIST_DIR}/tune_preset.cpp)
target_link_libraries(egonav_tune_preset PRIVATE egonav_pipeline CLI11::CLI11)
