// Third-party diagnostics off for the command-line tools, whose errors are
// our one line naming the file: OpenCV's log (persistence, video backends),
// FFmpeg's (via OpenCV) and, where its version has the switch, OpenImageIO's
// print of errors nobody retrieved. Call once, first thing in main().
// A user's own OPENCV_LOG_LEVEL / OPENCV_FFMPEG_LOGLEVEL is kept. (libpng's own
// error print, which OpenImageIO does not route, is not covered.)
#pragma once

namespace ellitrack::io {

void QuietThirdPartyLogs();

}  // namespace ellitrack::io
