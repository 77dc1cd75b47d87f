#include "body/yeadon.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <set>
#include <sstream>

#include "core/error.h"

namespace ellitrack::body {

namespace {

constexpr double kPi = std::numbers::pi;

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> MakeNames() {
  std::vector<std::string> n;
  auto add = [&n](const std::string& prefix, std::initializer_list<const char*> suffixes) {
    for (const char* s : suffixes) n.push_back(prefix + s);
  };
  add("Ls", {"1L", "2L", "3L", "4L", "5L", "6L", "7L", "8L", "0p", "1p", "2p", "3p", "5p", "6p", "7p", "0w",
             "1w", "2w", "3w", "4w", "4d"});
  for (const char* arm : {"La", "Lb"}) {
    add(arm, {"2L", "3L", "4L", "5L", "6L", "7L", "0p", "1p", "2p", "3p", "4p", "5p", "6p", "7p", "4w", "5w",
              "6w", "7w"});
  }
  for (const char* leg : {"Lj", "Lk"}) {
    add(leg, {"1L", "3L", "4L", "5L", "6L", "8L", "9L", "1p", "2p", "3p", "4p", "5p", "6p", "7p", "8p", "9p",
              "8w", "9w", "6d"});
  }
  return n;
}

bool ParseNumber(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*out);
}

}  // namespace

const std::vector<std::string>& YeadonMeasurementNames() {
  static const std::vector<std::string> names = MakeNames();
  return names;
}

double YeadonMeasurements::Get(const std::string& key) const {
  const auto it = metres.find(key);
  if (it == metres.end()) throw InputError(file, key, "missing measurement");
  return it->second;
}

YeadonMeasurements ReadYeadonMeasurements(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open measurement file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseYeadonMeasurements(ss.str(), path);
}

namespace {
std::string Text(double v) {
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}
}  // namespace

YeadonMeasurements ParseYeadonMeasurements(const std::string& text, const std::string& file) {
  const std::vector<std::string>& names = YeadonMeasurementNames();
  const std::set<std::string> known(names.begin(), names.end());
  YeadonMeasurements m;
  m.file = file;
  std::map<std::string, double> raw;
  double factor = 0.0;
  bool have_factor = false;
  std::set<std::string> seen;
  std::istringstream lines(text);
  std::string line;
  for (int line_no = 1; std::getline(lines, line); ++line_no) {
    const std::string content = Trim(line.substr(0, line.find('#')));
    if (content.empty()) continue;
    const std::string where = "line " + std::to_string(line_no);
    const auto colon = content.find(':');
    if (colon == std::string::npos) throw InputError(file, where, "expected 'key: value', got '" + content + "'");
    const std::string key = Trim(content.substr(0, colon));
    const std::string value_text = Trim(content.substr(colon + 1));
    if (!seen.insert(key).second) throw InputError(file, key, "duplicate key (" + where + ")");
    if (key != "measurementconversionfactor" && key != "totalmass" && !known.count(key)) {
      throw InputError(file, key, "unknown measurement name (" + where + ")");
    }
    double value = 0.0;
    if (value_text.empty()) throw InputError(file, key, "no value (" + where + ")");
    if (!ParseNumber(value_text, &value)) {
      throw InputError(file, key, "not a number: '" + value_text + "' (" + where + ")");
    }
    if (key == "totalmass") {  // <= 0: not measured
      if (value > 0.0 && !(value >= 1.0 && value <= 500.0))
        throw InputError(file, key, "must be 1 .. 500 kg, or <= 0 for not measured, got " + value_text + " (" + where + ")");
      m.total_mass_kg = value;
      continue;
    }
    if (!(value > 0.0)) {
      throw InputError(file, key, "must be positive, got " + value_text + " (" + where + ")");
    }
    if (key == "measurementconversionfactor") {
      factor = value;
      have_factor = true;
    } else {
      raw[key] = value;
    }
  }
  std::string missing;
  for (const std::string& n : names) {
    if (!raw.count(n)) missing += (missing.empty() ? "" : ", ") + n;
  }
  if (!missing.empty()) throw InputError(file, "", "missing measurements: " + missing);
  if (!have_factor) {
    throw InputError(file, "measurementconversionfactor", "missing (factor to metres, e.g. 0.01 for cm)");
  }
  // Every measurement is a length (level lengths, perimeters, widths, depths):
  // one outside 1 mm .. 3 m means a wrong conversion factor (1000 for 0.001).
  for (const auto& [k, v] : raw) {
    m.metres[k] = v * factor;
    if (!(m.metres[k] >= 0.001 && m.metres[k] <= 3.0))
      throw InputError(file, k, Text(m.metres[k]) + " m after measurementconversionfactor " + Text(factor) +
                                    " is not a human measurement (1 mm .. 3 m): the factor converts the file's units "
                                    "to metres (0.001 for mm, 0.01 for cm)");
  }
  return m;
}

std::string FormatYeadonMeasurements(const YeadonMeasurements& m) {
  std::ostringstream os;
  os << "# Yeadon (1990) measurements, yeadon package format; values in metres.\n";
  os << "measurementconversionfactor: 1\n";
  os << "totalmass: " << (m.total_mass_kg > 0.0 ? m.total_mass_kg : -1.0) << "\n";
  os << std::fixed << std::setprecision(5);
  for (const std::string& n : YeadonMeasurementNames()) os << n << ": " << m.Get(n) << "\n";
  return os.str();
}

YeadonMeasurements AverageMeasurements(const std::vector<YeadonMeasurements>& sets) {
  if (sets.empty()) throw InvalidArgument("AverageMeasurements: no measurement sets");
  YeadonMeasurements out;
  out.file = "<average>";
  double mass_sum = 0.0;
  int mass_count = 0;
  for (const YeadonMeasurements& s : sets) {
    for (const std::string& n : YeadonMeasurementNames()) out.metres[n] += s.Get(n) / static_cast<double>(sets.size());
    if (s.total_mass_kg > 0.0) {
      mass_sum += s.total_mass_kg;
      ++mass_count;
    }
  }
  out.total_mass_kg = mass_count > 0 ? mass_sum / mass_count : -1.0;
  return out;
}

double Stadium::Area() const { return kPi * radius * radius + 4.0 * radius * thickness; }

Stadium CircleFromPerimeter(double p) { return Stadium{p / (2.0 * kPi), 0.0, false}; }

Stadium StadiumFromPerimeterWidth(double p, double w, const std::string& label,
                                  std::vector<std::string>* warnings) {
  // w = 2(r + t), p = 2 pi r + 4 t  =>  t = (pi w - p) / (2 pi - 4), r = (p - 2 w) / (2 pi - 4).
  Stadium s;
  s.thickness = (kPi * w - p) / (2.0 * kPi - 4.0);
  s.radius = (p - 2.0 * w) / (2.0 * kPi - 4.0);
  if (s.radius <= 0.0 || s.thickness < 0.0) {
    if (warnings) {
      std::ostringstream os;
      os << label << ": perimeter/width = " << p / w << " is outside [2, pi]; set as a circle of the given perimeter";
      warnings->push_back(os.str());
    }
    s = CircleFromPerimeter(p);
  }
  return s;
}

Stadium StadiumFromDepthWidth(double d, double w, const std::string& label, std::vector<std::string>* warnings) {
  // Depth d = 2r: perimeter p = 2 w + (pi - 2) d, then as from perimeter and width.
  const double p = 2.0 * w + (kPi - 2.0) * d;
  Stadium s;
  s.thickness = (kPi * w - p) / (2.0 * kPi - 4.0);
  s.radius = (p - 2.0 * w) / (2.0 * kPi - 4.0);
  if (s.radius <= 0.0 || s.thickness < 0.0) {
    if (warnings) warnings->push_back(label + ": depth exceeds width; set as a circle of diameter = width");
    s = Stadium{0.5 * w, 0.0, false};
  }
  return s;
}

double StadiumSolidVolume(const Stadium& s0, const Stadium& s1, double h) {
  // Integrate area(z) = pi r^2 + 4 r t with r, t linear in z over [0, h].
  const double r0 = s0.radius, dr = s1.radius - s0.radius;
  const double t0 = s0.thickness, dt = s1.thickness - s0.thickness;
  const double int_r2 = r0 * r0 + r0 * dr + dr * dr / 3.0;
  const double int_rt = r0 * t0 + 0.5 * (r0 * dt + t0 * dr) + dr * dt / 3.0;
  return h * (kPi * int_r2 + 4.0 * int_rt);
}

double YeadonDensity(const std::string& group) {
  static const std::map<std::string, double> dempster = {
      {"head-neck", 1110.0}, {"shoulders", 1040.0}, {"thorax", 920.0}, {"abdomen-pelvis", 1010.0},
      {"upper-arm", 1070.0}, {"forearm", 1130.0},   {"hand", 1160.0},  {"thigh", 1050.0},
      {"lower-leg", 1090.0}, {"foot", 1100.0}};
  const auto it = dempster.find(group);
  if (it == dempster.end()) throw InvalidArgument("unknown Yeadon density group '" + group + "'");
  return it->second;
}

}  // namespace ellitrack::body
