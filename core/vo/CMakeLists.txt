egonav_add_library(vo
  SOURCES vo_options.cpp
  DEPS egonav_features egonav_geometry ${OpenCV_LIBS})
