#include "io/image_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "core/error.h"

namespace ellitrack::io {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Extensions (lower case, no dot) of every format OpenImageIO can read, from
// its "extension_list" attribute: "tiff:tif,tiff;png:png;...".
const std::set<std::string>& ReadableExtensions() {
  static const std::set<std::string> extensions = [] {
    std::set<std::string> out;
    const std::string list = OIIO::get_string_attribute("extension_list");
    size_t pos = 0;
    while (pos < list.size()) {
      size_t end = list.find(';', pos);
      if (end == std::string::npos) end = list.size();
      const std::string entry = list.substr(pos, end - pos);
      const size_t colon = entry.find(':');
      std::string exts = colon == std::string::npos ? entry : entry.substr(colon + 1);
      size_t p = 0;
      while (p <= exts.size()) {
        size_t comma = exts.find(',', p);
        if (comma == std::string::npos) comma = exts.size();
        if (comma > p) out.insert(Lower(exts.substr(p, comma - p)));
        p = comma + 1;
      }
      pos = end + 1;
    }
    return out;
  }();
  return extensions;
}

}  // namespace

bool IsReadableImageExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  if (ext.size() < 2) return false;
  return ReadableExtensions().count(Lower(ext.substr(1))) > 0;
}

cv::Mat ReadImageRgb8(const std::string& path, const std::string& field) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, field, "no such image file");
  // Keep colour as stored when there is alpha: OpenImageIO would otherwise
  // premultiply PNG/TIFF colour by alpha (black where alpha is 0).
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    std::string why = OIIO::geterror();
    if (why.empty()) why = "not an image OpenImageIO can read";
    throw InputError(path, field, "cannot open image: " + why);
  }
  const OIIO::ImageSpec& spec = in->spec();
  const int width = spec.width, height = spec.height, channels = spec.nchannels;
  if (width <= 0 || height <= 0 || channels <= 0)
    throw InputError(path, field, "image has no pixels");
  // Read all channels converted to 8 bits (OpenImageIO rescales 16-bit and
  // float data to the 8-bit range), then map the channel layout to RGB.
  // Float data (EXR, float TIFF) is read as float first and checked: nan or
  // inf would otherwise become black or white without a word; OpenImageIO's
  // own conversion then makes the 8 bits (the file is read once).
  const size_t count = static_cast<size_t>(width) * height * channels;
  std::vector<unsigned char> data(count);
  if (spec.format.is_floating_point()) {
    std::vector<float> f(count);
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, f.data()))
      throw InputError(path, field, "cannot read pixels: " + in->geterror());
    for (size_t i = 0; i < f.size(); ++i)
      if (!std::isfinite(f[i])) {
        const size_t p = i / static_cast<size_t>(channels);
        throw InputError(path, field,
                         "non-finite pixel value (nan or inf) at x " + std::to_string(p % static_cast<size_t>(width)) +
                             ", y " + std::to_string(p / static_cast<size_t>(width)));
      }
    if (!OIIO::convert_pixel_values(OIIO::TypeDesc::FLOAT, f.data(), OIIO::TypeDesc::UINT8, data.data(),
                                    static_cast<int>(count)))
      throw InputError(path, field, "cannot convert the float pixels to 8 bits");
  } else if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, data.data())) {
    throw InputError(path, field, "cannot read pixels: " + in->geterror());
  }
  in->close();
  cv::Mat rgb(height, width, CV_8UC3);
  const int grey = channels < 3;  // 1 or 2 channels: replicate channel 0
  for (int y = 0; y < height; ++y) {
    const unsigned char* src = data.data() + static_cast<size_t>(y) * width * channels;
    auto* dst = rgb.ptr<cv::Vec3b>(y);
    for (int x = 0; x < width; ++x, src += channels) {
      dst[x] = grey ? cv::Vec3b(src[0], src[0], src[0]) : cv::Vec3b(src[0], src[1], src[2]);
    }
  }
  return rgb;
}

void WriteImageRgb8(const std::string& path, const cv::Mat& rgb) {
  if (rgb.empty() || rgb.type() != CV_8UC3)
    throw InvalidArgument("WriteImageRgb8: " + path + ": image must be non-empty CV_8UC3 (RGB8)");
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw InputError(path, "", "no image writer for this extension: " + OIIO::geterror());
  OIIO::ImageSpec spec(rgb.cols, rgb.rows, 3, OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec)) throw InputError(path, "", "cannot create image: " + out->geterror());
  const cv::Mat continuous = rgb.isContinuous() ? rgb : rgb.clone();
  const bool ok = out->write_image(OIIO::TypeDesc::UINT8, continuous.data);
  const bool closed = out->close();
  if (!ok || !closed) throw InputError(path, "", "cannot write image: " + out->geterror());
}

void WritePng(const std::string& path, const cv::Mat& rgb) {
  if (Lower(std::filesystem::path(path).extension().string()) != ".png")
    throw InvalidArgument("WritePng: " + path + ": extension must be .png");
  WriteImageRgb8(path, rgb);
}

}  // namespace ellitrack::io
