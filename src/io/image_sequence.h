// An image sequence read with OpenImageIO: a directory of image files or a
// printf pattern ("cam1/%04d.png").
#pragma once

#include <string>
#include <vector>

#include "io/frame_source.h"

namespace ellitrack::io {

class ImageSequenceSource : public FrameSource {
 public:
  // Every regular file in `directory` whose extension OpenImageIO reads,
  // sorted in natural order (digit runs compared as numbers: "a2" < "a10";
  // ties broken by plain string order). Other files are ignored. If the names
  // are one prefix + number + suffix and the numbers skip a value, throws
  // InputError naming the directory and the missing frame: a dropped frame
  // would silently desynchronise the cameras. Also throws if no image is
  // found. Frame 0 is read here to fix size().
  static ImageSequenceSource FromDirectory(const std::string& directory);

  // Frame k is the file printf(pattern, first_index + k). The pattern must
  // contain exactly one integer conversion "%d" / "%0Nd" / "%Nd" ("%%" is a
  // literal '%'). Without `frame_count`, the frames are the consecutive
  // existing files from first_index on; a file among the kGapLookAhead
  // numbers after the first missing one is a gap (a lost frame would
  // desynchronise the cameras): InputError naming the missing file. Throws
  // InputError naming the pattern for a malformed pattern or a missing first
  // file (naming the first existing file among the kFirstIndexLookAhead
  // numbers after first_index, if any, and the first_index it needs).
  static constexpr int kGapLookAhead = 100;
  static constexpr int kFirstIndexLookAhead = 100000;
  static ImageSequenceSource FromPattern(const std::string& pattern, int first_index,
                                         std::optional<int> frame_count = std::nullopt);

  cv::Size size() const override { return size_; }
  int frame_count() const override { return static_cast<int>(files_.size()); }
  double fps() const override { return 0.0; }
  // Throws InputError(file, "frame <k>", ...) if the file is missing,
  // unreadable or not size().
  cv::Mat Read(int k) override;
  std::string name() const override { return name_; }

  // The file of frame k.
  const std::string& file(int k) const { return files_.at(static_cast<size_t>(k)); }

 private:
  ImageSequenceSource(std::string name, std::vector<std::string> files);

  std::string name_;
  std::vector<std::string> files_;
  cv::Size size_;
};

// Natural-order comparison of file names: digit runs compare as numbers.
bool NaturalLess(const std::string& a, const std::string& b);

// printf(pattern, index) for a pattern with one integer conversion; throws
// InputError(pattern, "", ...) if the pattern has none, several or another
// conversion.
std::string FormatPattern(const std::string& pattern, int index);

// True if `text` contains a printf integer conversion (used by OpenFrameSource).
bool LooksLikePattern(const std::string& text);

}  // namespace ellitrack::io
