// Typed errors shared by every ellitrack module.
//
// Library code never calls exit(): it throws one of these, and the command
// line front ends (src/app, tools/) print `what()` as one line and return a
// non-zero exit code. Messages name the file and the field at fault, e.g.
//   "session.toml: cameras.file: no such file 'calib/Calib.toml'".
#pragma once

#include <stdexcept>
#include <string>

namespace ellitrack {

// Base class: every error ellitrack throws derives from it.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file is missing, unreadable or malformed; or a field in it is invalid.
class InputError : public Error {
 public:
  using Error::Error;
  // "<file>: <field>: <what>"; an empty field is left out; line breaks in
  // `what` become "; " so the message stays one line.
  InputError(const std::string& file, const std::string& field, const std::string& what);
};

// Arguments to a library call are inconsistent (sizes, NaN, empty batch...).
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

// A numerical method could not produce a trustworthy answer (degenerate
// geometry, divergence); the message says why.
class NumericalError : public Error {
 public:
  using Error::Error;
};

}  // namespace ellitrack
