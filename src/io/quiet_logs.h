// Third-party diagnostics off for the command-line tools, whose errors are
// our one line naming the file: OpenCV's log (persistence, video backends)
// and FFmpeg's (via OpenCV). Call once, first thing in main(). A user's own
// OPENCV_LOG_LEVEL / OPENCV_FFMPEG_LOGLEVEL is kept. Not covered: a truncated
// PNG, for which libpng still prints a line of its own before ours.
#pragma once

namespace ellitrack::io {

void QuietThirdPartyLogs();

}  // namespace ellitrack::io
