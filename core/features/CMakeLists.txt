egonav_add_library(features
  SOURCES feature_options.cpp orb_extractor.cpp sift_extractor.cpp mnn_matcher.cpp keypoint_grid.cpp
          classical_factory.cpp
  DEPS egonav_util ${OpenCV_LIBS} nlohmann_json::nlohmann_json Eigen3::Eigen)
add_subdirectory(learned)
