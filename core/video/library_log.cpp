#include "core/video/library_log.h"

#include <cstdlib>
#include <string>

#include <opencv2/core/utils/logger.hpp>

extern "C" {
#include <libavutil/log.h>
}

namespace egonav::video {

void QuietLibraryLogs() {
  const char* keep = std::getenv("EGONAV_LIBRARY_LOG");
  const bool verbose = keep && std::string(keep) != "" && std::string(keep) != "0";
  // Set either way: left at FFmpeg's default (info), the decoder would lower
  // it to errors only on opening a video (av_decoder.cpp).
  av_log_set_level(verbose ? AV_LOG_WARNING : AV_LOG_FATAL);
  cv::utils::logging::setLogLevel(verbose ? cv::utils::logging::LOG_LEVEL_WARNING
                                          : cv::utils::logging::LOG_LEVEL_ERROR);
}

}  // namespace egonav::video
