egonav_add_test(video_test
  SOURCES video_test.cpp seek_test.cpp packet_index_test.cpp scrub_proxy_test.cpp keyframe_previews_test.cpp video_fixtures.cpp
  DEPS egonav_video ${OpenCV_LIBS})
