egonav_add_library(vo
  SOURCES vo_options.cpp two_view.cpp visual_odometry.cpp relpose_eval.cpp
  DEPS egonav_features egonav_geometry ${OpenCV_LIBS})
