#include "common.h"

#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/folder.h"

namespace ellitrack::calibrate {

std::vector<std::pair<std::string, std::string>> ParseNamedOrdered(const std::vector<std::string>& items,
                                                                   const std::string& option) {
  std::vector<std::pair<std::string, std::string>> out;
  std::set<std::string> seen;
  for (const std::string& item : items) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw InputError("command line", option, "expected NAME=VALUE, got '" + item + "'");
    }
    const std::string name = item.substr(0, eq);
    if (!seen.insert(name).second) throw InputError("command line", option, "camera '" + name + "' given twice");
    out.emplace_back(name, item.substr(eq + 1));
  }
  return out;
}

void CheckOutputFile(const std::string& path, const std::string& option, const std::string& extension) {
  std::string lower = path;
  for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (lower.size() <= extension.size() || !lower.ends_with(extension))
    throw InputError(path, option, "must name a " + extension + " file (other formats: ellitrack-calibrate convert)");
  RequireParentFolder(path, option);
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string folder = parent.empty() ? "." : parent.string();
  std::error_code ec;
  if (::access(folder.c_str(), W_OK) != 0) throw InputError(path, option, "its folder " + folder + " is not writable");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, option, "is a folder, not a file");
}

std::map<std::string, std::string> ParseNamed(const std::vector<std::string>& items, const std::string& option) {
  std::map<std::string, std::string> out;
  for (auto& [k, v] : ParseNamedOrdered(items, option)) out[k] = v;
  return out;
}

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

void PrintCamera(const camera::Camera& c) {
  const glm::dvec3 centre = c.Centre();
  std::cout << "  " << c.name << ": " << c.width << "x" << c.height << " px, fx " << Fixed(c.fx) << " fy " << Fixed(c.fy)
            << " cx " << Fixed(c.cx) << " cy " << Fixed(c.cy) << " px\n"
            << "    distortion k1 " << Fixed(c.distortion[0], 5) << " k2 " << Fixed(c.distortion[1], 5) << " p1 "
            << Fixed(c.distortion[2], 5) << " p2 " << Fixed(c.distortion[3], 5) << " k3 " << Fixed(c.distortion[4], 5)
            << "\n    centre (" << Fixed(centre.x, 4) << ", " << Fixed(centre.y, 4) << ", " << Fixed(centre.z, 4)
            << ") m\n";
}

}  // namespace ellitrack::calibrate
