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

}  // namespace ellitrack
