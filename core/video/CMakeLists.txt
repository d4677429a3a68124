# FFmpeg (through pkg-config): libavformat demuxes (the fast frame index and
# decoding), libavcodec decodes, libswscale converts to BGR; OpenCV does the rest.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)

egonav_add_library(video
  SOURCES frame_source.cpp frame_convert.cpp video_file_source.cpp image_folder_source.cpp
          prefetch_source.cpp frame_index.cpp packet_index.cpp av_common.cpp av_decoder.cpp video_writer.cpp
          scrub_proxy.cpp keyframe_previews.cpp library_log.cpp content_signature.cpp
  DEPS egonav_util ${OpenCV_LIBS} PkgConfig::LIBAV Threads::Threads nlohmann_json::nlohmann_json)
