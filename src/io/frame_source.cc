#include "io/frame_source.h"

#include <cctype>
#include <charconv>
#include <filesystem>

#include "core/error.h"
#include "io/image_sequence.h"
#include "io/video_source.h"

namespace ellitrack::io {

std::string SizeText(cv::Size size) { return std::to_string(size.width) + "x" + std::to_string(size.height); }

namespace {
// A still-image file name (OpenImageIO's own list also names video formats).
bool IsStillImage(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* e : {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".exr", ".bmp", ".dpx", ".hdr", ".pfm", ".ppm",
                        ".pgm", ".pnm", ".webp", ".tga", ".jp2"})
    if (ext == e) return true;
  return false;
}
}  // namespace

std::unique_ptr<FrameSource> OpenFrameSource(const std::string& spec, const SourceOptions& options) {
  if (spec.empty()) throw InputError("(empty input)", "", "no image sequence or video given");
  std::error_code ec;
  if (std::filesystem::is_directory(spec, ec))
    return std::make_unique<ImageSequenceSource>(ImageSequenceSource::FromDirectory(spec));
  if (LooksLikePattern(spec))
    return std::make_unique<ImageSequenceSource>(
        ImageSequenceSource::FromPattern(spec, options.first_index, options.frame_count));
  if (spec.find('%') != std::string::npos && !std::filesystem::exists(spec, ec))
    FormatPattern(spec, 0);  // throws: explains what is wrong with the pattern
  if (IsStillImage(spec) && std::filesystem::is_regular_file(spec, ec))
    throw InputError(spec, "", "a single image, not a sequence: give its folder, or a printf pattern such as "
                               "cam1/%04d.png");
  return std::make_unique<VideoSource>(spec);
}

namespace {
// Parses a whole non-negative integer, or nullopt for an empty string.
std::optional<int> ParseIndex(std::string_view s, const std::string& text) {
  if (s.empty()) return std::nullopt;
  int value = 0;
  const auto [ptr, err] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (err != std::errc() || ptr != s.data() + s.size() || value < 0)
    throw InvalidArgument("frame range '" + text + "': '" + std::string(s) +
                          "' is not a non-negative integer (expected A:B)");
  return value;
}
}  // namespace

FrameRange ParseFrameRange(const std::string& text, int frame_count) {
  const size_t colon = text.find(':');
  FrameRange range;
  if (colon == std::string::npos) {
    const auto a = ParseIndex(text, text);
    if (!a) throw InvalidArgument("frame range is empty (expected A:B)");
    range = {*a, *a + 1};
  } else {
    const std::string_view view(text);
    range.begin = ParseIndex(view.substr(0, colon), text).value_or(0);
    range.end = ParseIndex(view.substr(colon + 1), text).value_or(frame_count);
  }
  if (range.end > frame_count)
    throw InvalidArgument("frame range '" + text + "' ends after the last frame (" + std::to_string(frame_count) +
                          " frames: 0.." + std::to_string(frame_count - 1) + "; B is exclusive)");
  if (range.begin >= range.end)
    throw InvalidArgument("frame range '" + text + "' is empty (frames A .. B-1 with A < B)");
  return range;
}

void CheckCalibrationSize(const FrameSource& source, const std::string& camera, int calib_width,
                          int calib_height) {
  const cv::Size calib(calib_width, calib_height);
  if (source.size() != calib)
    throw InputError(source.name(), "camera " + camera,
                     "images are " + SizeText(source.size()) + " but the calibration is for " + SizeText(calib));
}

void CheckFrameSize(const cv::Mat& image, cv::Size expected, const std::string& file, int k) {
  if (image.size() != expected)
    throw InputError(file, "frame " + std::to_string(k),
                     "size " + SizeText(image.size()) + " differs from frame 0's " + SizeText(expected));
}

}  // namespace ellitrack::io
