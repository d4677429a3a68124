egonav_add_library(features
  SOURCES feature_options.cpp
  DEPS egonav_util ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
