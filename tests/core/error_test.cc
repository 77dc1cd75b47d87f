#include "core/error.h"

#include <catch2/catch.hpp>

using ellitrack::InputError;

TEST_CASE("InputError names file and field on one line", "[core]") {
  const InputError e("session.toml", "cameras.file", "no such file 'x'");
  CHECK(std::string(e.what()) == "session.toml: cameras.file: no such file 'x'");
  const InputError no_field("a.csv", "", "empty file");
  CHECK(std::string(no_field.what()) == "a.csv: empty file");
  // A library's multi-line report stays on one line.
  const InputError multi("f.png", "frame 0", "cannot read pixels: Read error\r\nPNG read error: IDAT\nPNG library error\n");
  CHECK(std::string(multi.what()) == "f.png: frame 0: cannot read pixels: Read error; PNG read error: IDAT; PNG library error");
}
