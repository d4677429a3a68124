egonav_add_test(features_test
  SOURCES features_test.cpp
  DEPS egonav_features ${OpenCV_LIBS})
