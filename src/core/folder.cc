#include "core/folder.h"

#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace ellitrack {

void CreateFolder(const std::string& path, const std::string& field) {
  if (path.empty()) throw InputError("(empty path)", field, "cannot create the folder: no path given");
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (!ec && std::filesystem::is_directory(path, ec)) return;
  const std::string reason = ec ? ec.message() : "a file of that name is in the way";
  throw InputError(path, field, "cannot create the folder: " + reason);
}

void RequireParentFolder(const std::string& path, const std::string& field) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    throw InputError(path, field, "its folder " + parent.string() + " does not exist");
}

void RefuseIfPresent(const std::string& path, const std::string& name, const std::string& field, const std::string& why) {
  std::error_code ec;
  const std::filesystem::path file = std::filesystem::path(path) / name;
  if (std::filesystem::exists(file, ec)) throw InputError(file.string(), field, why);
}

}  // namespace ellitrack
