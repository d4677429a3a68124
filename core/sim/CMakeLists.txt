egonav_add_library(sim
  SOURCES intent.cpp walker.cpp texture.cpp scene_paint.cpp scene.cpp renderer.cpp
          simulate.cpp
  DEPS egonav_video egonav_dataset egonav_motion egonav_geometry egonav_util Threads::Threads ${OpenCV_LIBS}
       nlohmann_json::nlohmann_json Eigen3::Eigen)
# The per-pixel loop calls sqrt/floor; without errno handling they stay inline.
set_source_files_properties(renderer.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
