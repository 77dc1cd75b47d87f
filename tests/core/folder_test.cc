#include "core/folder.h"

#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include "common/temp_dir.h"
#include "core/error.h"

namespace ellitrack {
namespace {

TEST_CASE("CreateFolder makes nested folders and keeps existing ones", "[core][folder]") {
  test_support::TempDir tmp;
  const std::string nested = tmp.File("a/b/c");
  CreateFolder(nested, "--out");
  CHECK(std::filesystem::is_directory(nested));
  CHECK_NOTHROW(CreateFolder(nested, "--out"));  // already there
}

TEST_CASE("CreateFolder names the folder and its field when it cannot", "[core][folder]") {
  using Catch::Matchers::Contains;
  test_support::TempDir tmp;
  const std::string file = tmp.File("afile");
  std::ofstream(file) << "x";
  CHECK_THROWS_AS(CreateFolder(file, "--out"), InputError);
  CHECK_THROWS_WITH(CreateFolder(file, "--out"), Contains(file + ": --out: cannot create the folder"));
  CHECK_THROWS_WITH(CreateFolder(file + "/sub", "--out"), Contains(file + "/sub: --out: cannot create the folder"));
  CHECK_THROWS_WITH(CreateFolder("", "--out-dir"), Contains("--out-dir: cannot create the folder: no path given"));
}

}  // namespace
}  // namespace ellitrack
