egonav_add_library(motion
  SOURCES action.cpp motion_options.cpp project.cpp filters.cpp discretize.cpp mounting.cpp
          motion_pipeline.cpp label_eval.cpp transition_timing.cpp yaw_source.cpp
  DEPS egonav_geometry egonav_util nlohmann_json::nlohmann_json Eigen3::Eigen)
