// Helpers shared by the ellitrack-calibrate commands.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "camera/camera.h"

namespace ellitrack::calibrate {

// "NAME=VALUE" options, e.g. --camera cam1=cam1.csv; throws InputError
// ("command line", option, ...) when malformed or a name repeats.
std::map<std::string, std::string> ParseNamed(const std::vector<std::string>& items, const std::string& option);
// The same, keeping command-line order.
std::vector<std::pair<std::string, std::string>> ParseNamedOrdered(const std::vector<std::string>& items,
                                                                   const std::string& option);

// Checks an output file before any work is done: `path` must end in
// `extension` (case-insensitive, e.g. ".toml") and its folder must exist
// and be writable. Throws InputError(path, option, ...) naming what is wrong.
void CheckOutputFile(const std::string& path, const std::string& option, const std::string& extension);

// Prints the intrinsics and pose of a camera, one line each.
void PrintCamera(const camera::Camera& c);

// "12.34" with `digits` decimals.
std::string Fixed(double v, int digits = 2);

}  // namespace ellitrack::calibrate
