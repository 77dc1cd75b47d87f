// The motion assets (assets/motions/*.csv, written by
// tools/motions/make_motions.py): readable pose tables with the adult model's
// DoF in model order, within its limits, and for the synthetic half-twisting
// somersault exactly the paper's Table 1 ranges.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

#include <catch2/catch.hpp>

#include "body/model.h"
#include "body/model_io.h"
#include "io/result_csv.h"

namespace ellitrack {
namespace {

std::string SourceDir() {
  const char* d = std::getenv("ELLITRACK_SOURCE_DIR");
  return d ? d : ELLITRACK_DEFAULT_SOURCE_DIR;
}

const body::BodyModel& Adult() {
  static const body::BodyModel model = body::LoadModel(SourceDir() + "/assets/models/adult.toml");
  return model;
}

io::PoseTable Motion(const std::string& name) { return io::ReadPoseCsv(SourceDir() + "/assets/motions/" + name + ".csv"); }

std::vector<double> Column(const io::PoseTable& t, const std::string& name) {
  const int i = body::FindDof(Adult(), name);
  REQUIRE(i >= 0);
  std::vector<double> v;
  for (const auto& row : t.rows) v.push_back(row.dof[static_cast<std::size_t>(i)]);
  return v;
}

double Range(const std::vector<double>& v) {
  double lo = v[0], hi = v[0];
  for (double x : v) lo = std::min(lo, x), hi = std::max(hi, x);
  return hi - lo;
}

double MaxStep(const std::vector<double>& v) {
  double m = 0.0;
  for (std::size_t k = 1; k < v.size(); ++k) m = std::max(m, std::abs(v[k] - v[k - 1]));
  return m;
}

TEST_CASE("Every motion asset is a pose table of the adult model within its limits") {
  const std::map<std::string, std::size_t> frames = {
      {"half_twisting_somersault", 11}, {"star_jump", 19}, {"piked_somersault", 22}};
  for (const auto& [name, count] : frames) {
    INFO(name);
    const io::PoseTable t = Motion(name);
    CHECK(t.dof_names == body::DofNames(Adult()));
    REQUIRE(t.rows.size() == count);
    for (std::size_t k = 0; k < t.rows.size(); ++k) {
      CHECK(t.rows[k].frame == static_cast<int>(k));
      CHECK(t.rows[k].score == 0.0);
      CHECK(body::LimitViolations(Adult(), body::Pose{t.rows[k].dof}).empty());
      for (double v : t.rows[k].dof) CHECK(std::isfinite(v));
    }
    // Smooth and plausible: no angle jumps more than 70 deg, nothing moves more than 0.3 m per frame.
    for (const std::string& dof : body::DofNames(Adult())) {
      INFO(dof);
      CHECK(MaxStep(Column(t, dof)) <= (dof.rfind("root_", 0) == 0 && dof.size() == 6 ? 0.3 : 70.0));
    }
  }
}

TEST_CASE("The half-twisting somersault moves exactly Table 1's ten variables over Table 1's ranges") {
  const io::PoseTable t = Motion("half_twisting_somersault");
  // Table 1 (metres / degrees).
  const std::map<std::string, double> ranges = {
      {"root_z", 0.790},         {"root_x", 0.980},
      {"root_y", 0.010},         {"root_somersault", 282.0},
      {"root_tilt", 6.0},        {"root_twist", 175.0},
      {"l_shoulder_abduction", 130.0}, {"r_shoulder_abduction", 130.0},
      {"l_hip_flexion", 40.0},   {"r_hip_flexion", 40.0}};
  for (const std::string& dof : body::DofNames(Adult())) {
    INFO(dof);
    const auto it = ranges.find(dof);
    const double want = it == ranges.end() ? 0.0 : it->second;
    CHECK(Range(Column(t, dof)) == Approx(want).margin(1e-9));
  }
  // Arms: changes of up to 70 deg between frames, as in the paper.
  const double arm_step =
      std::max(MaxStep(Column(t, "l_shoulder_abduction")), MaxStep(Column(t, "r_shoulder_abduction")));
  CHECK(arm_step <= 70.0);
  CHECK(arm_step >= 50.0);
  // Ballistic pelvis: x and y linear, z a parabola with second difference -g dt^2.
  const double dt = t.rows[1].time - t.rows[0].time;
  CHECK(dt == Approx(0.08));
  for (std::size_t k = 1; k < t.rows.size(); ++k) CHECK(t.rows[k].time - t.rows[k - 1].time == Approx(dt).margin(2e-6));
  const std::vector<double> x = Column(t, "root_x"), y = Column(t, "root_y"), z = Column(t, "root_z");
  for (std::size_t k = 1; k + 1 < z.size(); ++k) {
    CHECK(x[k + 1] - 2 * x[k] + x[k - 1] == Approx(0.0).margin(2e-5));
    CHECK(y[k + 1] - 2 * y[k] + y[k - 1] == Approx(0.0).margin(2e-5));
    CHECK(z[k + 1] - 2 * z[k] + z[k - 1] == Approx(-9.81 * dt * dt).margin(2e-5));
  }
  // Directions: travel forwards (+x), a forward (positive) somersault, arms abducted (positive).
  CHECK(x.back() > x.front());
  CHECK(Column(t, "root_somersault").back() > Column(t, "root_somersault").front());
  for (double a : Column(t, "l_shoulder_abduction")) CHECK(a > 0.0);
  for (double a : Column(t, "r_hip_flexion")) CHECK(a >= 0.0);
}

TEST_CASE("The star jump and the piked somersault do what their names say") {
  const io::PoseTable star = Motion("star_jump");
  CHECK(Range(Column(star, "l_shoulder_abduction")) >= 120.0);
  CHECK(Range(Column(star, "r_hip_abduction")) >= 30.0);
  CHECK(Range(Column(star, "root_somersault")) < 15.0);
  const io::PoseTable pike = Motion("piked_somersault");
  const std::vector<double> s = Column(pike, "root_somersault");
  CHECK(s.back() - s.front() == Approx(360.0).margin(1e-6));
  for (std::size_t k = 1; k < s.size(); ++k) CHECK(s[k] > s[k - 1]);
  const std::vector<double> hip = Column(pike, "l_hip_flexion");
  CHECK(*std::max_element(hip.begin(), hip.end()) >= 100.0);
  CHECK(hip.back() < 20.0);
}

}  // namespace
}  // namespace ellitrack
