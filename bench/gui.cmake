# egonav_bench_gui: studio UI figures with no display (EGL): frame time while
# playing with all overlays, seek latency, parameter -> strip latency on a
# 10-minute session, resident memory with a long 1080p video open.
if(TARGET egonav_ui)
  add_executable(egonav_bench_gui ${CMAKE_CURRENT_LIST_DIR}/bench_gui.cpp)
  target_link_libraries(egonav_bench_gui PRIVATE egonav_ui CLI11::CLI11)
  target_compile_options(egonav_bench_gui PRIVATE -Wall -Wextra)
endif()
