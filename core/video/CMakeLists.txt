# libavformat (through pkg-config) demuxes packets for the fast frame index;
# decoding goes through OpenCV's FFmpeg backend.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)

egonav_add_library(video
  SOURCES frame_source.cpp frame_convert.cpp video_file_source.cpp image_folder_source.cpp
          prefetch_source.cpp frame_index.cpp packet_index.cpp
  DEPS egonav_util ${OpenCV_LIBS} PkgConfig::LIBAV Threads::Threads)
