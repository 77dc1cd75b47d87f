// Shared by the end-to-end tests of the `ellitrack` binary (tests/app,
// tests/eval, tests/synth): run it with arguments, capture stdout, stderr and
// the exit code, and check the one-line error convention. The test target
// defines ELLITRACK_BIN (the binary's path).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "common/temp_dir.h"

namespace ellitrack::test_support {

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliResult {
  int code;
  std::string out, err;
};

// Runs `ellitrack <args>` with stdin from /dev/null; stdout and stderr go
// through files in `dir`.
inline CliResult Run(const TempDir& dir, const std::string& args) {
  const std::string cmd = std::string(ELLITRACK_BIN) + " " + args + " >" + dir.File("stdout.txt") + " 2>" +
                          dir.File("stderr.txt") + " </dev/null";
  const int status = std::system(cmd.c_str());
  return {WEXITSTATUS(status), Slurp(dir.File("stdout.txt")), Slurp(dir.File("stderr.txt"))};
}

// One line "ellitrack: error: ...<part>..." and exit code 1.
inline void RequireOneLineError(const CliResult& r, const std::string& part) {
  INFO("stderr: " << r.err);
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Matchers::Contains("ellitrack: error: ") && Catch::Matchers::Contains(part));
  CHECK(r.err.find('\n') == r.err.size() - 1);
}

}  // namespace ellitrack::test_support
