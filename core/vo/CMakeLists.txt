egonav_add_library(vo
  SOURCES vo_options.cpp two_view.cpp speed_chain.cpp visual_odometry.cpp match_refinement.cpp floor_plane.cpp relpose_eval.cpp feature_log.cpp
  DEPS egonav_features egonav_geometry egonav_util ${OpenCV_LIBS} ZLIB::ZLIB)
