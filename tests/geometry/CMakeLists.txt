egonav_add_test(geometry_test
  SOURCES camera_test.cpp rotation_test.cpp tum_test.cpp
  DEPS egonav_geometry)
