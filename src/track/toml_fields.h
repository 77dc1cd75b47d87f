// Typed, key-checked access to one TOML table of a session or schedule file;
// errors are InputError "<file>: <path>.<key>: <what>". Borrows the table.
#pragma once

#include <charconv>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <toml++/toml.h>

#include "core/error.h"

namespace ellitrack::track {

// Shortest text that reads back to the same double (for TOML we write).
inline std::string ShortestDouble(double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Typed access to one TOML table, errors naming "<file>: <path>.<key>".
// Every number read is finite: TOML's nan and inf are refused for every key.
class Fields {
 public:
  Fields(const toml::table& t, std::string file, std::string path)
      : t_(t), file_(std::move(file)), path_(std::move(path)) {}

  std::string Key(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(file_, Key(key), what);
  }
  void CheckKeys(const std::set<std::string>& allowed) const {
    for (const auto& [key, node] : t_)
      if (!allowed.count(std::string(key.str()))) Fail(std::string(key.str()), "unknown key");
  }
  std::optional<double> Number(const std::string& key) const {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    const std::optional<double> v = n->value<double>();
    if (!v || !n->is_number()) Fail(key, "expected a number");
    if (!std::isfinite(*v)) Fail(key, "must be a finite number, not " + std::string(std::isnan(*v) ? "nan" : "inf"));
    return v;
  }
  std::optional<bool> Bool(const std::string& key) const {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    if (!n->is_boolean()) Fail(key, "expected true or false");
    return **n->as_boolean();
  }
  std::optional<std::string> String(const std::string& key) const {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) Fail(key, "expected a string");
    return std::string(**n->as_string());
  }
  // A frame range: the text "A:B" (io::ParseFrameRange), or a whole number
  // for that one frame (frames = 2 is frames = "2").
  std::optional<std::string> FrameRangeText(const std::string& key) const {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    if (n->is_integer()) return std::to_string(**n->as_integer());
    if (!n->is_string()) Fail(key, "expected a frame range (\"A:B\", \"A:\", \":B\") or a frame number");
    return std::string(**n->as_string());
  }
  // A file or folder name: absent is "", an empty string is an error (it
  // would otherwise read as absent, or as the session's own folder).
  std::string Path(const std::string& key) const {
    const std::optional<std::string> v = String(key);
    if (v && v->empty()) Fail(key, "must not be empty (leave the key out instead)");
    return v.value_or("");
  }
  std::optional<std::vector<std::string>> Strings(const std::string& key) const {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    if (!a) Fail(key, "expected an array of strings");
    std::vector<std::string> out;
    for (const toml::node& e : *a) {
      if (!e.is_string()) Fail(key, "expected an array of strings");
      out.emplace_back(**e.as_string());
    }
    return out;
  }
  // A number or an array of numbers.
  std::optional<std::vector<double>> Numbers(const std::string& key) const {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    const char* what = "expected a number or a non-empty array of numbers";
    auto number = [&](const toml::node& e) {
      const std::optional<double> v = e.value<double>();
      if (!v || !e.is_number()) Fail(key, what);
      if (!std::isfinite(*v)) Fail(key, "must hold finite numbers only (no nan or inf)");
      return *v;
    };
    if (n->is_number()) return std::vector<double>{number(*n)};
    const toml::array* a = n->as_array();
    if (!a || a->empty()) Fail(key, what);
    std::vector<double> out;
    for (const toml::node& e : *a) out.push_back(number(e));
    return out;
  }
  const toml::array* Tables(const std::string& key) const {
    const toml::node* n = t_.get(key);
    if (!n) return nullptr;
    const toml::array* a = n->as_array();
    if (!a || !a->is_array_of_tables() || a->empty()) Fail(key, "expected a non-empty array of tables ([[" + key + "]])");
    return a;
  }
  double Positive(const std::string& key, double fallback) const {
    const double v = Number(key).value_or(fallback);
    if (!(v > 0)) Fail(key, "must be > 0");
    return v;
  }
  double NonNegative(const std::string& key, double fallback) const {
    const double v = Number(key).value_or(fallback);
    if (!(v >= 0)) Fail(key, "must be >= 0");
    return v;
  }
  std::optional<int> Integer(const std::string& key) const {
    const std::optional<double> v = Number(key);
    if (!v) return std::nullopt;
    if (!(*v >= -2147483648.0 && *v <= 2147483647.0) || *v != std::floor(*v))
      Fail(key, "expected an integer (32-bit)");
    return static_cast<int>(*v);
  }
  glm::dvec3 Vec3(const std::string& key, glm::dvec3 fallback) const {
    const toml::node* n = t_.get(key);
    if (!n) return fallback;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) Fail(key, "expected an array of 3 numbers");
    glm::dvec3 out;
    for (std::size_t i = 0; i < 3; ++i) {
      const std::optional<double> v = a->get(i)->value<double>();
      if (!v || !a->get(i)->is_number()) Fail(key, "expected an array of 3 numbers");
      if (!std::isfinite(*v)) Fail(key, "must hold 3 finite numbers (no nan or inf)");
      out[static_cast<int>(i)] = *v;
    }
    return out;
  }
  // The sub-table `key` ([key]), or `empty` when absent.
  const toml::table& SubTable(const std::string& key, const toml::table& empty) const {
    const toml::node* n = t_.get(key);
    if (!n) return empty;
    if (!n->is_table()) Fail(key, "expected a table ([" + key + "])");
    return *n->as_table();
  }
  const std::string& file() const { return file_; }
  const toml::table& table() const { return t_; }

 private:
  const toml::table& t_;
  std::string file_, path_;
};

}  // namespace ellitrack::track
