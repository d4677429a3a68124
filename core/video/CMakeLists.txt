egonav_add_library(video
  SOURCES frame_source.cpp frame_convert.cpp video_file_source.cpp image_folder_source.cpp
          prefetch_source.cpp frame_index.cpp
  DEPS egonav_util ${OpenCV_LIBS} Threads::Threads)
