#include "camera/points_csv.h"

#include <cctype>
#include <fstream>
#include <map>
#include <set>

#include "camera/csv.h"
#include "core/error.h"

namespace ellitrack::camera {
namespace {

// Case-insensitive equality (headers "X" and "x" are the same column).
bool SameLetters(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

std::string Join(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ",") + n;
  return list;
}

// Rows of a `name,<numeric columns...>` file with `columns` numeric values,
// header skipped; checks names are present and unique.
std::vector<std::pair<std::string, std::vector<double>>> ReadNamedRows(const std::string& path, size_t columns,
                                                                       const std::vector<std::string>& what) {
  std::vector<CsvRow> rows = ReadCsv(path);
  std::vector<std::pair<std::string, std::vector<double>>> out;
  std::set<std::string> seen;
  for (size_t r = 0; r < rows.size(); ++r) {
    const CsvRow& row = rows[r];
    if (row.fields.size() != columns + 1) {
      throw InputError(path, "line " + std::to_string(row.line),
                       "expected " + std::to_string(columns + 1) + " comma-separated fields, got " +
                           std::to_string(row.fields.size()));
    }
    // A first row with no number among its values is a header; its value
    // columns must be ours, in order (a swapped u,v read by position would be
    // silently wrong). Image points may also be headed x,y.
    bool header = r == 0;
    for (size_t c = 0; c < columns; ++c) header = header && !LooksNumeric(row.fields[c + 1]);
    if (header) {
      for (size_t c = 0; c < columns; ++c) {
        const std::string& got = row.fields[c + 1];
        const bool alias = columns == 2 && SameLetters(got, c == 0 ? "x" : "y");
        if (!SameLetters(got, what[c]) && !alias)
          throw InputError(path, "line " + std::to_string(row.line) + " column " + std::to_string(c + 2),
                           "header '" + got + "' where '" + what[c] + "' is expected (columns: name," + Join(what) + ")");
      }
      continue;
    }
    const std::string& name = row.fields[0];
    if (name.empty()) throw InputError(path, "line " + std::to_string(row.line) + " name", "empty point name");
    if (!seen.insert(name).second) {
      throw InputError(path, "line " + std::to_string(row.line) + " name", "point '" + name + "' appears twice");
    }
    std::vector<double> v;
    for (size_t c = 0; c < columns; ++c) v.push_back(ParseFinite(row.fields[c + 1], path, row.line, what[c]));
    out.emplace_back(name, std::move(v));
  }
  if (out.empty()) throw InputError(path, "", "no points");
  return out;
}

}  // namespace

std::vector<ControlPoint> ReadControlPoints(const std::string& path) {
  std::vector<ControlPoint> out;
  for (auto& [name, v] : ReadNamedRows(path, 3, {"X", "Y", "Z"})) out.push_back({name, {v[0], v[1], v[2]}});
  return out;
}

std::vector<ImagePoint> ReadImagePoints(const std::string& path) {
  std::vector<ImagePoint> out;
  for (auto& [name, v] : ReadNamedRows(path, 2, {"u", "v"})) out.push_back({name, {v[0], v[1]}});
  return out;
}

void WriteControlPoints(const std::string& path, const std::vector<ControlPoint>& points) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "", "cannot write file");
  out.precision(17);
  out << "name,X,Y,Z\n";
  for (const auto& p : points) out << p.name << ',' << p.xyz.x << ',' << p.xyz.y << ',' << p.xyz.z << '\n';
}

void WriteImagePoints(const std::string& path, const std::vector<ImagePoint>& points) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "", "cannot write file");
  out.precision(17);
  out << "name,u,v\n";
  for (const auto& p : points) out << p.name << ',' << p.uv.x << ',' << p.uv.y << '\n';
}

Correspondences Match(const std::vector<ControlPoint>& control, const std::vector<ImagePoint>& image,
                      const std::string& image_file) {
  std::map<std::string, cv::Point3d> by_name;
  for (const auto& c : control) by_name[c.name] = c.xyz;
  Correspondences out;
  for (const auto& q : image) {
    const auto it = by_name.find(q.name);
    if (it == by_name.end()) {
      throw InputError(image_file, q.name, "image point '" + q.name + "' has no control point of that name");
    }
    out.names.push_back(q.name);
    out.world.push_back(it->second);
    out.pixels.push_back(q.uv);
  }
  return out;
}

}  // namespace ellitrack::camera
