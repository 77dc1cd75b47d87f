#include "body/rotation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/core.hpp>

namespace ellitrack::body {

namespace {

// Element (row, col) of a column-major glm matrix.
double At(const glm::dmat3& m, int row, int col) { return m[col][row]; }

}  // namespace

double Radians(double degrees) { return degrees * (std::numbers::pi / 180.0); }
double Degrees(double radians) { return radians * (180.0 / std::numbers::pi); }

glm::dmat3 AxisRotation(const glm::dvec3& axis, double radians) {
  // Rodrigues: R = c I + s [a]x + (1 - c) a a^T.
  const double c = std::cos(radians);
  const double s = std::sin(radians);
  const double t = 1.0 - c;
  const glm::dvec3& a = axis;
  glm::dmat3 r;
  r[0] = glm::dvec3(c + t * a.x * a.x, t * a.x * a.y + s * a.z, t * a.x * a.z - s * a.y);
  r[1] = glm::dvec3(t * a.x * a.y - s * a.z, c + t * a.y * a.y, t * a.y * a.z + s * a.x);
  r[2] = glm::dvec3(t * a.x * a.z + s * a.y, t * a.y * a.z - s * a.x, c + t * a.z * a.z);
  return r;
}

glm::dmat3 JointRotation(const Joint& joint, const std::array<double, 3>& q) {
  glm::dmat3 r(1.0);
  for (int k = 0; k < 3; ++k) {
    const int a = joint.order[k];
    r = r * AxisRotation(joint.axis[a].Vector(), q[a]);
  }
  return r;
}

const Joint& RootRotationJoint() {
  static const Joint joint = [] {
    Joint j;
    j.name = "root";
    j.axis = {SignedAxis{1, 1}, SignedAxis{0, 1}, SignedAxis{2, 1}};
    j.order = {0, 1, 2};
    return j;
  }();
  return joint;
}

glm::dmat3 RootRotation(double somersault, double tilt, double twist) {
  return JointRotation(RootRotationJoint(), {somersault, tilt, twist});
}

std::array<double, 3> DecomposeJointRotation(const Joint& joint, const glm::dmat3& r) {
  // With axes s1 e_i, s2 e_j, s3 e_k applied in sequence, r = Ri(s1 q1) Rj(s2 q2)
  // Rk(s3 q3): a Tait-Bryan sequence over the permutation (i, j, k) with parity
  // eps (+1 for cyclic permutations). Standard closed form:
  //   b = asin(eps r_ik), a = atan2(-eps r_jk, r_kk), g = atan2(-eps r_ij, r_ii).
  const int i = joint.axis[joint.order[0]].index;
  const int j = joint.axis[joint.order[1]].index;
  const int k = joint.axis[joint.order[2]].index;
  const double eps = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double cb = std::hypot(At(r, i, i), At(r, i, j));
  const double b = std::atan2(eps * At(r, i, k), cb);
  // First angle from the last column (ill-conditioned near gimbal lock, where
  // only a +- g matters and the row-j form is used instead) ...
  const double a = cb > 1e-9 ? std::atan2(-eps * At(r, j, k), At(r, k, k))
                             : std::atan2(eps * At(r, k, j), At(r, j, j));
  // ... then the last angle from what remains, m = Rj(b)^T Ri(a)^T r = Rk(g),
  // so that the three always reproduce r.
  glm::dvec3 ei(0.0), ej(0.0), ek(0.0);
  ei[i] = 1.0;
  ej[j] = 1.0;
  ek[k] = 1.0;
  const glm::dmat3 m = glm::transpose(AxisRotation(ei, a) * AxisRotation(ej, b)) * r;
  const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
  const double g = std::atan2(At(m, k2, k1), At(m, k1, k1));
  std::array<double, 3> q{};
  const std::array<double, 3> seq = {a, b, g};
  for (int n = 0; n < 3; ++n) {
    const int angle = joint.order[n];
    q[angle] = seq[n] * joint.axis[angle].sign;
  }
  return q;
}

double RotationDistance(const glm::dmat3& a, const glm::dmat3& b) {
  const glm::dmat3 d = glm::transpose(a) * b;
  const double c = 0.5 * (d[0][0] + d[1][1] + d[2][2] - 1.0);
  // acos is ill-conditioned near 0 and pi; atan2 of |axis part| and cos is not.
  const double s = 0.5 * std::sqrt((d[1][2] - d[2][1]) * (d[1][2] - d[2][1]) + (d[2][0] - d[0][2]) * (d[2][0] - d[0][2]) +
                                   (d[0][1] - d[1][0]) * (d[0][1] - d[1][0]));
  return std::atan2(s, c);
}

namespace {

// The angle triple inside `lo`..`hi` (radians) whose rotation is nearest r,
// by coordinate ascent from `t` (clamped first): with the other two angles
// fixed, trace(r^T JointRotation) = c0 + c1 cos x + c2 sin x in angle x, so
// each step is exact (the interval's best point of a sinusoid).
std::array<double, 3> FitInsideLimits(const Joint& joint, const glm::dmat3& r, std::array<double, 3> t,
                                      const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  for (int a = 0; a < 3; ++a) t[a] = std::clamp(t[a], lo[a], hi[a]);
  for (int sweep = 0; sweep < 50; ++sweep) {
    double moved = 0.0;
    for (int k = 0; k < 3; ++k) {
      // JointRotation = before * R(axis, x) * after.
      glm::dmat3 before(1.0), after(1.0);
      for (int m = 0; m < 3; ++m) {
        const int angle = joint.order[m];
        const glm::dmat3 e = AxisRotation(joint.axis[angle].Vector(), t[angle]);
        if (m < k) before = before * e;
        if (m > k) after = after * e;
      }
      const int angle = joint.order[k];
      const glm::dvec3 u = joint.axis[angle].Vector();
      const glm::dmat3 c = after * glm::transpose(r) * before;  // trace(c R(u, x)) is the objective
      const double tr = c[0][0] + c[1][1] + c[2][2];
      const double utcu = glm::dot(u, c * u);
      glm::dmat3 ux(0.0);  // [u]x, column-major
      ux[1][0] = -u.z;
      ux[2][0] = u.y;
      ux[0][1] = u.z;
      ux[2][1] = -u.x;
      ux[0][2] = -u.y;
      ux[1][2] = u.x;
      const glm::dmat3 cu = c * ux;
      const double c1 = tr - utcu, c2 = cu[0][0] + cu[1][1] + cu[2][2];
      auto value = [&](double x) { return c1 * std::cos(x) + c2 * std::sin(x); };
      // The sinusoid's peak within half a turn of the current value (a
      // local fit never wraps by a turn) if it lies inside the limits, else
      // the better end of the interval within that half turn.
      constexpr double kTurn = 2.0 * std::numbers::pi;
      double peak = std::atan2(c2, c1);
      peak += kTurn * std::round((t[angle] - peak) / kTurn);
      const double from = std::max(lo[angle], t[angle] - 0.5 * kTurn), to = std::min(hi[angle], t[angle] + 0.5 * kTurn);
      const double best = peak >= from && peak <= to ? peak : (value(from) >= value(to) ? from : to);
      moved = std::max(moved, std::abs(best - t[angle]));
      t[angle] = best;
    }
    if (moved < 1e-12) break;
  }
  return t;
}

}  // namespace

std::array<double, 3> NearestJointAngles(const Joint& joint, const glm::dmat3& r, const std::array<double, 3>& near,
                                         const std::array<Limits, 3>& limits) {
  constexpr double kPi = std::numbers::pi;
  const std::array<double, 3> q = DecomposeJointRotation(joint, r);
  std::array<double, 3> other = q;
  for (int a = 0; a < 3; ++a) other[a] = a == joint.order[1] ? kPi - q[a] : q[a] + kPi;
  std::array<double, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) {
    lo[a] = Radians(limits[a].min);
    hi[a] = Radians(limits[a].max);
  }
  struct Option {
    std::array<double, 3> angles;
    double rotation_error = 0.0;  // radians between r and the triple's rotation
    double distance = 0.0;        // squared distance to `near`
  };
  auto make = [&](std::array<double, 3> t) {
    Option o;
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      t[a] += 2.0 * kPi * std::round((near[a] - t[a]) / (2.0 * kPi));
      // The nearest whole turn outside the limits: the next one may lie inside.
      for (double turn : {2.0 * kPi, -2.0 * kPi})
        if ((t[a] < lo[a] || t[a] > hi[a]) && t[a] + turn >= lo[a] && t[a] + turn <= hi[a]) t[a] += turn;
      inside = inside && t[a] >= lo[a] && t[a] <= hi[a];
    }
    if (!inside) {
      t = FitInsideLimits(joint, r, t, lo, hi);
      o.rotation_error = RotationDistance(JointRotation(joint, t), r);
    }
    for (int a = 0; a < 3; ++a) o.distance += (t[a] - near[a]) * (t[a] - near[a]);
    o.angles = t;
    return o;
  };
  // A third option: the fit into the limits from `near` itself. At a
  // gimbal lock (middle angle +-90) the exact triples form a family that
  // the decomposition's two miss, `near`'s among them.
  Option c;
  c.angles = FitInsideLimits(joint, r, near, lo, hi);
  c.rotation_error = RotationDistance(JointRotation(joint, c.angles), r);
  for (int k = 0; k < 3; ++k) c.distance += (c.angles[k] - near[k]) * (c.angles[k] - near[k]);
  // The nearest r, then (among those as near, within 1e-9 rad) the nearest `near`.
  constexpr double kSame = 1e-9;
  const std::array<Option, 3> options = {make(q), make(other), c};
  const Option* best = &options[0];
  for (const Option& o : options)
    if (o.rotation_error < best->rotation_error - kSame ||
        (o.rotation_error <= best->rotation_error + kSame && o.distance < best->distance))
      best = &o;
  return best->angles;
}

std::optional<glm::dmat3> BestFitRotation(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b,
                                          const std::vector<double>& w) {
  cv::Matx33d h = cv::Matx33d::zeros();  // h = sum w b a^T
  for (std::size_t n = 0; n < a.size(); ++n) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) h(r, c) += w[n] * b[n][r] * a[n][c];
    }
  }
  cv::Matx33d u, vt;
  cv::Matx31d s;
  cv::SVD::compute(h, s, u, vt);
  if (!(s(1) > 1e-9 * s(0))) return std::nullopt;  // rank < 2
  cv::Matx33d d = cv::Matx33d::eye();
  if (cv::determinant(u * vt) < 0.0) d(2, 2) = -1.0;
  const cv::Matx33d rot = u * d * vt;
  glm::dmat3 out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[c][r] = rot(r, c);
  }
  return out;
}

}  // namespace ellitrack::body
