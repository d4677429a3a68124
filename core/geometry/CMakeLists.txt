egonav_add_library(geometry
  SOURCES camera.cpp tum.cpp rotation.cpp relative_motion.cpp
  DEPS egonav_util Eigen3::Eigen)
