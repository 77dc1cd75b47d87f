#include "io/image_sequence.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/error.h"
#include "io/image_file.h"

namespace ellitrack::io {
namespace fs = std::filesystem;
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// One integer conversion found in a printf pattern: pattern[begin, end) is
// "%[0][width]d".
struct Conversion {
  size_t begin = 0, end = 0;
  bool zero_pad = false;
  int width = 0;
};

// Finds the conversions of `pattern`; throws for any '%' that is neither
// "%%" nor an integer conversion.
std::vector<Conversion> FindConversions(const std::string& pattern) {
  std::vector<Conversion> found;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      ++i;
      continue;
    }
    Conversion c;
    c.begin = i;
    size_t j = i + 1;
    if (j < pattern.size() && pattern[j] == '0') c.zero_pad = true, ++j;
    while (j < pattern.size() && IsDigit(pattern[j])) c.width = c.width * 10 + (pattern[j++] - '0');
    if (j >= pattern.size() || pattern[j] != 'd' || c.width > 32)
      throw InputError(pattern, "", "only %d, %0Nd and %Nd conversions (and %%) are allowed in a frame pattern");
    c.end = j + 1;
    found.push_back(c);
    i = j;
  }
  return found;
}

// The last run of digits in `name`: prefix, number text, suffix.
struct Numbered {
  std::string prefix, digits, suffix;
};
std::optional<Numbered> SplitLastNumber(const std::string& name) {
  size_t end = name.size();
  while (end > 0 && !IsDigit(name[end - 1])) --end;
  if (end == 0) return std::nullopt;
  size_t begin = end;
  while (begin > 0 && IsDigit(name[begin - 1])) --begin;
  return Numbered{name.substr(0, begin), name.substr(begin, end - begin), name.substr(end)};
}

// Throws if the file names are prefix + number + suffix with a gap.
void CheckNoGap(const std::string& directory, const std::vector<std::string>& files) {
  if (files.size() < 2) return;
  std::vector<long long> numbers;
  std::optional<Numbered> first;
  for (const auto& file : files) {
    const auto n = SplitLastNumber(fs::path(file).filename().string());
    if (!n || n->digits.size() > 15) return;
    if (!first) first = n;
    if (n->prefix != first->prefix || n->suffix != first->suffix) return;  // not one numbered series
    numbers.push_back(std::stoll(n->digits));
  }
  std::sort(numbers.begin(), numbers.end());
  for (size_t i = 1; i < numbers.size(); ++i) {
    if (numbers[i] == numbers[i - 1] + 1) continue;
    if (numbers[i] == numbers[i - 1]) {
      throw InputError(directory, "", "two image files carry frame number " + std::to_string(numbers[i]));
    }
    throw InputError(directory, "frame " + std::to_string(i),
                     "missing image: the files jump from number " + std::to_string(numbers[i - 1]) + " to " +
                         std::to_string(numbers[i]) + " ('" + first->prefix + std::to_string(numbers[i - 1] + 1) +
                         first->suffix + "' or similar is absent)");
  }
}

}  // namespace

bool NaturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (IsDigit(a[i]) && IsDigit(b[j])) {
      size_t ie = i, je = j;
      while (ie < a.size() && IsDigit(a[ie])) ++ie;
      while (je < b.size() && IsDigit(b[je])) ++je;
      size_t iz = i, jz = j;  // skip leading zeros, then longer run = larger
      while (iz + 1 < ie && a[iz] == '0') ++iz;
      while (jz + 1 < je && b[jz] == '0') ++jz;
      const std::string_view da(a.data() + iz, ie - iz), db(b.data() + jz, je - jz);
      if (da.size() != db.size()) return da.size() < db.size();
      if (da != db) return da < db;
      i = ie, j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  if ((a.size() - i) != (b.size() - j)) return (a.size() - i) < (b.size() - j);
  return a < b;  // equal up to leading zeros: plain order decides
}

bool LooksLikePattern(const std::string& text) {
  try {
    return FindConversions(text).size() == 1;
  } catch (const InputError&) {
    return false;
  }
}

std::string FormatPattern(const std::string& pattern, int index) {
  const auto conversions = FindConversions(pattern);
  if (conversions.size() != 1)
    throw InputError(pattern, "", "a frame pattern needs exactly one %d-style conversion");
  const Conversion& c = conversions[0];
  if (index < 0) throw InvalidArgument(pattern + ": negative frame number " + std::to_string(index));
  std::string number = std::to_string(index);
  const size_t width = static_cast<size_t>(c.width);
  if (number.size() < width) number.insert(0, width - number.size(), c.zero_pad ? '0' : ' ');
  auto unescape = [](const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
      out += s[i];
      if (s[i] == '%' && i + 1 < s.size() && s[i + 1] == '%') ++i;
    }
    return out;
  };
  return unescape(pattern.substr(0, c.begin)) + number + unescape(pattern.substr(c.end));
}

ImageSequenceSource::ImageSequenceSource(std::string name, std::vector<std::string> files)
    : name_(std::move(name)), files_(std::move(files)) {
  const cv::Mat first = ReadImageRgb8(files_.front(), "frame 0");
  size_ = first.size();
}

ImageSequenceSource ImageSequenceSource::FromDirectory(const std::string& directory) {
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) throw InputError(directory, "", "no such directory");
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(directory, ec)) {
    if (entry.is_regular_file(ec) && IsReadableImageExtension(entry.path().string()))
      files.push_back(entry.path().string());
  }
  if (ec) throw InputError(directory, "", "cannot list directory: " + ec.message());
  if (files.empty()) throw InputError(directory, "", "no image files (of any format OpenImageIO reads)");
  std::sort(files.begin(), files.end(), [](const std::string& a, const std::string& b) {
    return NaturalLess(fs::path(a).filename().string(), fs::path(b).filename().string());
  });
  CheckNoGap(directory, files);
  return ImageSequenceSource(directory, std::move(files));
}

ImageSequenceSource ImageSequenceSource::FromPattern(const std::string& pattern, int first_index,
                                                     std::optional<int> frame_count) {
  if (frame_count && *frame_count <= 0)
    throw InvalidArgument(pattern + ": frame count must be positive, got " + std::to_string(*frame_count));
  std::vector<std::string> files;
  std::error_code ec;
  if (frame_count) {
    for (int k = 0; k < *frame_count; ++k) files.push_back(FormatPattern(pattern, first_index + k));
  } else {
    int index = first_index;
    for (;; ++index) {
      std::string file = FormatPattern(pattern, index);
      if (!fs::is_regular_file(file, ec)) break;
      files.push_back(std::move(file));
    }
    // The sequence ends at its first missing number; a file soon after it
    // means a gap (a lost frame), not the end: refuse rather than truncate.
    if (!files.empty())
      for (int later = index + 1; later <= index + kGapLookAhead; ++later)
        if (fs::is_regular_file(FormatPattern(pattern, later), ec))
          throw InputError(pattern, "frame " + std::to_string(index - first_index),
                           "missing image '" + FormatPattern(pattern, index) + "' while '" +
                               FormatPattern(pattern, later) + "' exists (a gap in the sequence)");
  }
  if (!fs::is_regular_file(files.empty() ? FormatPattern(pattern, first_index) : files.front(), ec)) {
    // A recording trimmed at its start (files from 0100 on): say which number to give.
    std::string hint;
    for (int later = first_index + 1; later <= first_index + kFirstIndexLookAhead; ++later)
      if (fs::is_regular_file(FormatPattern(pattern, later), ec)) {
        hint = "; the first file is '" + FormatPattern(pattern, later) + "': set the camera's first_index = " +
               std::to_string(later) + " (frame 0 is the file numbered first_index)";
        break;
      }
    throw InputError(pattern, "frame 0",
                     "missing first image '" + FormatPattern(pattern, first_index) + "' (first index " +
                         std::to_string(first_index) + ")" + hint);
  }
  return ImageSequenceSource(pattern, std::move(files));
}

cv::Mat ImageSequenceSource::Read(int k) {
  if (k < 0 || k >= frame_count())
    throw InvalidArgument(name_ + ": frame " + std::to_string(k) + " out of range 0.." +
                          std::to_string(frame_count() - 1));
  const std::string& path = files_[static_cast<size_t>(k)];
  cv::Mat image = ReadImageRgb8(path, "frame " + std::to_string(k));
  CheckFrameSize(image, size_, path, k);
  return image;
}

}  // namespace ellitrack::io
