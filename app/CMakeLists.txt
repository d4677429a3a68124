# Thin executables: argument parsing and calls into core/pipeline.
add_executable(egonav main.cpp cli_common.cpp cli_process.cpp cli_batch.cpp cli_export.cpp cli_sim.cpp
  cli_eval.cpp cli_relpose.cpp cli_inspect.cpp cli_proxy.cpp unknown_flag.cpp)
target_include_directories(egonav PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(egonav PRIVATE egonav_pipeline egonav_sim egonav_video CLI11::CLI11)
target_compile_definitions(egonav PRIVATE EGONAV_VERSION="${PROJECT_VERSION}")

if(EGONAV_BUILD_GUI)
  include(gui.cmake OPTIONAL)
endif()
