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
  if (keep && std::string(keep) != "" && std::string(keep) != "0") return;
  av_log_set_level(AV_LOG_FATAL);
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
}

}  // namespace egonav::video
