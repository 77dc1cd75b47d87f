#include "io/montage.h"

#include <cstdio>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/folder.h"
#include "io/frame_source.h"
#include "io/image_file.h"

namespace ellitrack::io {

cv::Mat ComposeMontage(const std::vector<cv::Mat>& panels) {
  if (panels.empty()) throw InvalidArgument("montage: no panels");
  for (size_t i = 0; i < panels.size(); ++i) {
    const cv::Mat& p = panels[i];
    if (p.empty() || p.type() != CV_8UC3)
      throw InvalidArgument("montage: panel " + std::to_string(i) + " is empty or not RGB8 (CV_8UC3)");
    if (p.rows != panels[0].rows)
      throw InvalidArgument("montage: panel " + std::to_string(i) + " is " + SizeText(p.size()) +
                            ", not the height of panel 0 (" + SizeText(panels[0].size()) + ")");
  }
  cv::Mat out;
  cv::hconcat(panels, out);
  return out;
}

MontageVideoWriter::MontageVideoWriter(std::string path, MontageOptions options)
    : path_(std::move(path)), options_(std::move(options)) {
  if (!(options_.fps > 0.0)) throw InvalidArgument(path_ + ": montage fps must be positive");
  if (!(options_.scale > 0.0)) throw InvalidArgument(path_ + ": montage scale must be positive");
  if (options_.fourcc.size() != 4) throw InvalidArgument(path_ + ": codec must be a four-character code");
  std::filesystem::path p(path_);
  png_dir_ = (p.parent_path() / (p.stem().string() + "_png")).string();
}

MontageVideoWriter::~MontageVideoWriter() { Close(); }

void MontageVideoWriter::Open(cv::Size size) {
  const std::string& c = options_.fourcc;
  const int fourcc = cv::VideoWriter::fourcc(c[0], c[1], c[2], c[3]);
  if (!video_.open(path_, cv::CAP_FFMPEG, fourcc, options_.fps, size, true) || !video_.isOpened()) {
    fell_back_ = true;
    CreateFolder(png_dir_, "montage PNG fallback folder");
    note_ = path_ + ": OpenCV cannot write codec " + c + " here; writing a PNG sequence to " + png_dir_ + " instead";
  }
  opened_ = true;
  size_ = size;
}

void MontageVideoWriter::Write(const std::vector<cv::Mat>& panels) {
  cv::Mat frame = ComposeMontage(panels);
  if (options_.scale != 1.0) {
    cv::Mat scaled;
    cv::resize(frame, scaled, cv::Size(), options_.scale, options_.scale,
               options_.scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
    frame = scaled;
  }
  if (frame.cols % 2 || frame.rows % 2) {
    cv::Mat padded;
    cv::copyMakeBorder(frame, padded, 0, frame.rows % 2, 0, frame.cols % 2, cv::BORDER_REPLICATE);
    frame = padded;
  }
  if (!opened_) Open(frame.size());
  if (frame.size() != size_)
    throw InvalidArgument(path_ + ": montage frame " + std::to_string(frames_) + " is " + SizeText(frame.size()) +
                          ", the first was " + SizeText(size_));
  if (fell_back_) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", frames_);
    WritePng((std::filesystem::path(png_dir_) / name).string(), frame);
  } else {
    cv::Mat bgr;
    cv::cvtColor(frame, bgr, cv::COLOR_RGB2BGR);
    video_.write(bgr);
  }
  ++frames_;
}

void MontageVideoWriter::Close() {
  if (video_.isOpened()) video_.release();
}

}  // namespace ellitrack::io
