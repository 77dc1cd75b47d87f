#include "io/quiet_logs.h"

#include <cstdlib>

#include <opencv2/core/utils/logger.hpp>

namespace ellitrack::io {

void QuietThirdPartyLogs() {
  if (!std::getenv("OPENCV_LOG_LEVEL")) cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);  // AV_LOG_QUIET; read when OpenCV first opens a video
}

}  // namespace ellitrack::io
