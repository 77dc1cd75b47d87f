#include "body/ik.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "body/kinematics.h"
#include "body/rotation.h"
#include "core/error.h"
#include "core/parallel.h"

namespace ellitrack::body {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int SegmentOfDof(int d) { return d < kRootDofCount ? 0 : (d - kRootDofCount) / kAnglesPerJoint + 1; }
bool IsAngle(int d) { return d >= 3; }

// Solves a x = b for symmetric positive definite a (n x n, row-major) by
// Cholesky; false if a is not positive definite.
bool CholeskySolve(std::vector<double> a, std::vector<double> b, int n, std::vector<double>* x) {
  for (int j = 0; j < n; ++j) {
    double d = a[j * n + j];
    for (int k = 0; k < j; ++k) d -= a[j * n + k] * a[j * n + k];
    if (!(d > 0.0)) return false;
    const double l = std::sqrt(d);
    a[j * n + j] = l;
    for (int i = j + 1; i < n; ++i) {
      double s = a[i * n + j];
      for (int k = 0; k < j; ++k) s -= a[i * n + k] * a[j * n + k];
      a[i * n + j] = s / l;
    }
  }
  for (int i = 0; i < n; ++i) {
    double s = b[i];
    for (int k = 0; k < i; ++k) s -= a[i * n + k] * b[k];
    b[i] = s / a[i * n + i];
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = b[i];
    for (int k = i + 1; k < n; ++k) s -= a[k * n + i] * b[k];
    b[i] = s / a[i * n + i];
  }
  *x = b;
  return true;
}

// The least-squares problem in internal units: x in metres and radians.
class Problem {
 public:
  Problem(const BodyModel& model, const PointTargets& targets, const Pose& initial, const IkOptions& options)
      : model_(model), targets_(targets), points_(PointDefs(model)), w2_(options.prior_weight * options.prior_weight) {
    const std::vector<Limits> limits = DofLimits(model);
    const int n = model.DofCount();
    for (int d = 0; d < n; ++d) {
      const double k = IsAngle(d) ? Radians(1.0) : 1.0;
      lo_.push_back(limits[d].min * k);
      hi_.push_back(limits[d].max * k);
      x0_.push_back(limits[d].Clamp(initial.dof[d]) * k);
      free_.push_back(options.free.empty() || options.free[d]);
    }
    // in_subtree_[s][t]: segment t is s or a descendant of s.
    in_subtree_.assign(model.segments.size(), std::vector<bool>(model.segments.size(), false));
    for (int t = 0; t < model.SegmentCount(); ++t) {
      for (int s = t;; s = model.segments[s].parent) {
        in_subtree_[s][t] = true;
        if (s == 0) break;
      }
    }
  }

  const std::vector<double>& x0() const { return x0_; }
  double lo(int d) const { return lo_[d]; }
  double hi(int d) const { return hi_[d]; }
  bool free(int d) const { return free_[d]; }
  bool InSubtree(int root, int seg) const { return in_subtree_[root][seg]; }
  const std::vector<PointDef>& points() const { return points_; }
  bool HasTarget(int k) const { return targets_[k].has_value(); }
  const glm::dvec3& Target(int k) const { return *targets_[k]; }
  int DofCount() const { return static_cast<int>(x0_.size()); }

  Pose ToPose(const std::vector<double>& x) const {
    Pose p{x};
    for (int d = 3; d < static_cast<int>(x.size()); ++d) p.dof[d] = Degrees(x[d]);
    return p;
  }

  double Cost(const std::vector<double>& x, const std::vector<int>& dofs, const std::vector<int>& pts) const {
    const KinematicState st = ComputeKinematics(model_, ToPose(x));
    double c = 0.0;
    for (int k : pts) {
      const glm::dvec3 r = st.world_from_segment[points_[k].segment] * points_[k].local - *targets_[k];
      c += glm::dot(r, r);
    }
    for (int d : dofs) c += w2_ * (x[d] - x0_[d]) * (x[d] - x0_[d]);
    return c;
  }

  // Levenberg-Marquardt over `dofs` (all free) fitting the points `pts`,
  // iterates clamped into the limits; returns the iterations taken.
  int Minimise(std::vector<double>* x, const std::vector<int>& dofs, const std::vector<int>& pts, int max_iter) const {
    const int n = static_cast<int>(dofs.size());
    if (n == 0) return 0;
    double cost = Cost(*x, dofs, pts);
    double mu = 1e-3;
    int it = 0;
    for (; it < max_iter; ++it) {
      std::vector<double> h(static_cast<std::size_t>(n * n), 0.0), g(n, 0.0);
      Normal(*x, dofs, pts, &h, &g);
      // Hold DoF at a limit that the gradient pushes further out.
      std::vector<bool> hold(n, false);
      for (int j = 0; j < n; ++j) {
        const int d = dofs[j];
        hold[j] = ((*x)[d] <= lo_[d] && g[j] > 0.0) || ((*x)[d] >= hi_[d] && g[j] < 0.0);
      }
      bool accepted = false;
      double new_cost = cost;
      std::vector<double> xn;
      for (int tries = 0; tries < 12 && !accepted; ++tries, mu *= 4.0) {
        std::vector<double> a = h, b(n), step;
        for (int j = 0; j < n; ++j) {
          b[j] = hold[j] ? 0.0 : -g[j];
          for (int i = 0; i < n; ++i) {
            if (hold[i] || hold[j]) a[i * n + j] = (i == j) ? 1.0 : 0.0;
          }
          a[j * n + j] += mu * a[j * n + j] + 1e-15;
        }
        if (!CholeskySolve(a, b, n, &step)) continue;
        xn = *x;
        for (int j = 0; j < n; ++j) {
          const int d = dofs[j];
          xn[d] = std::min(hi_[d], std::max(lo_[d], xn[d] + step[j]));
        }
        new_cost = Cost(xn, dofs, pts);
        if (new_cost < cost) accepted = true;
      }
      if (!accepted) break;
      mu = std::max(mu / 12.0, 1e-12);  // undo the last *4 and relax
      const double decrease = cost - new_cost;
      *x = xn;
      cost = new_cost;
      if (decrease <= 1e-14 * cost + 1e-30) break;
    }
    return it;
  }

 private:
  // Gauss-Newton normal equations h = J^T J + w2 I, g = J^T r + w2 (x - x0).
  void Normal(const std::vector<double>& x, const std::vector<int>& dofs, const std::vector<int>& pts,
              std::vector<double>* h, std::vector<double>* g) const {
    const int n = static_cast<int>(dofs.size());
    const KinematicState st = ComputeKinematics(model_, ToPose(x));
    std::vector<glm::dvec3> col(n);
    for (int k : pts) {
      const glm::dvec3 p = st.world_from_segment[points_[k].segment] * points_[k].local;
      const glm::dvec3 r = p - *targets_[k];
      for (int j = 0; j < n; ++j) {
        const int d = dofs[j];
        if (!in_subtree_[SegmentOfDof(d)][points_[k].segment]) {
          col[j] = glm::dvec3(0.0);
        } else if (d < 3) {
          col[j] = st.dof_axis[d];
        } else {
          col[j] = glm::cross(st.dof_axis[d], p - st.dof_centre[d]);
        }
      }
      for (int i = 0; i < n; ++i) {
        (*g)[i] += glm::dot(col[i], r);
        for (int j = 0; j <= i; ++j) (*h)[i * n + j] += glm::dot(col[i], col[j]);
      }
    }
    for (int i = 0; i < n; ++i) {
      (*h)[i * n + i] += w2_;
      (*g)[i] += w2_ * (x[dofs[i]] - x0_[dofs[i]]);
      for (int j = 0; j < i; ++j) (*h)[j * n + i] = (*h)[i * n + j];
    }
  }

  const BodyModel& model_;
  const PointTargets& targets_;
  std::vector<PointDef> points_;
  double w2_;
  std::vector<double> lo_, hi_, x0_;
  std::vector<bool> free_;
  std::vector<std::vector<bool>> in_subtree_;
};

// Angle equivalent to `a` (mod 2 pi) nearest to `near` within [lo, hi], or a
// clamped `a` if none is inside.
double NearestEquivalent(double a, double near, double lo, double hi) {
  const double two_pi = 2.0 * std::numbers::pi;
  const double k = std::round((near - a) / two_pi);
  double best = std::min(hi, std::max(lo, a));
  double best_dist = std::numeric_limits<double>::infinity();
  for (double m = k - 1; m <= k + 1; ++m) {
    const double c = a + m * two_pi;
    if (c >= lo && c <= hi && std::abs(c - near) < best_dist) {
      best = c;
      best_dist = std::abs(c - near);
    }
  }
  return best;
}

// Step (1): the root from the points fixed to the pelvis: best-fit rotation
// when they determine one, then translation, then a local refinement.
void StartRoot(const Problem& pr, std::vector<double>* x) {
  std::vector<int> pts, dofs;
  glm::dvec3 ca(0.0), cb(0.0);
  for (int k = 0; k < static_cast<int>(pr.points().size()); ++k) {
    if (pr.points()[k].segment == 0 && pr.HasTarget(k)) pts.push_back(k);
  }
  for (int d = 0; d < kRootDofCount; ++d) {
    if (pr.free(d)) dofs.push_back(d);
  }
  if (pts.empty() || dofs.empty()) return;
  for (int k : pts) {
    ca += pr.points()[k].local / static_cast<double>(pts.size());
    cb += pr.Target(k) / static_cast<double>(pts.size());
  }
  std::vector<glm::dvec3> a, b;
  for (int k : pts) {
    a.push_back(pr.points()[k].local - ca);
    b.push_back(pr.Target(k) - cb);
  }
  glm::dmat3 rot = RootRotation((*x)[3], (*x)[4], (*x)[5]);
  if (const std::optional<glm::dmat3> fit = BestFitRotation(a, b, std::vector<double>(a.size(), 1.0))) {
    const std::array<double, 3> q = DecomposeJointRotation(RootRotationJoint(), *fit);
    for (int i = 0; i < 3; ++i) {
      const int d = 3 + i;
      if (pr.free(d)) (*x)[d] = NearestEquivalent(q[i], pr.x0()[d], pr.lo(d), pr.hi(d));
    }
    rot = RootRotation((*x)[3], (*x)[4], (*x)[5]);
  }
  const glm::dvec3 t = cb - rot * ca;
  for (int d = 0; d < 3; ++d) {
    if (pr.free(d)) (*x)[d] = std::min(pr.hi(d), std::max(pr.lo(d), t[d]));
  }
  pr.Minimise(x, dofs, pts, 50);
}

constexpr int kStartIterations = 30;

// Levenberg-Marquardt over `dofs` from each point of the 3^n grid over the
// DoF `grid` (at 1/6, 1/2 and 5/6 of their ranges; other DoF from `x`);
// keeps the lowest-cost result in *best.
void GridSearch(const Problem& pr, const std::vector<int>& grid, const std::vector<int>& dofs,
                const std::vector<int>& pts, const std::vector<double>& x, std::vector<double>* best,
                double* best_cost) {
  std::size_t combos = 1;
  for (std::size_t i = 0; i < grid.size(); ++i) combos *= 3;
  // The starts are independent: fitted in parallel, then taken in grid
  // order, so the result is the same as fitting them one after another.
  std::vector<std::vector<double>> fitted(combos, x);
  std::vector<double> costs(combos);
  ParallelFor(combos, [&](std::size_t c) {
    std::vector<double>& xs = fitted[c];
    std::size_t code = c;
    for (int d : grid) {
      xs[d] = pr.lo(d) + (pr.hi(d) - pr.lo(d)) * (1.0 + 2.0 * static_cast<double>(code % 3)) / 6.0;
      code /= 3;
    }
    pr.Minimise(&xs, dofs, pts, kStartIterations);
    costs[c] = pr.Cost(xs, dofs, pts);
  });
  for (std::size_t c = 0; c < combos; ++c)
    if (costs[c] < *best_cost * (1.0 - 1e-9)) {
      *best = fitted[c];
      *best_cost = costs[c];
    }
}

// Step (2) for the joint of segment s: a window of joints around it - the
// parent's joint (unless the parent is the root), s's joint and its
// children's joints - fitted to the points fixed to those segments, from a
// 3 x 3 x 3 grid of starts over s's own free angles (the current values are
// tried first and suffice when they already fit; if no start fits, the grid
// is repeated over s's and the parent's angles together). The parent is included
// because its twist about its own axis (e.g. the clavicle's) is not fixed by
// its own points but can make s's targets unreachable within s's limits; the
// children because s's twist is only seen through their points.
constexpr int kWindow = 2;

void StartJoint(const Problem& pr, const BodyModel& model, int s, std::vector<double>* x) {
  // Generations below s (0 = s itself), or -1 if seg is not in s's subtree.
  auto depth = [&](int seg) {
    for (int g = 0;; ++g, seg = model.segments[seg].parent) {
      if (seg == s) return g;
      if (seg == 0) return -1;
    }
  };
  const int parent = model.segments[s].parent;
  auto near = [&](int seg) {
    const int g = depth(seg);
    return (g >= 0 && g < kWindow) || (parent != 0 && seg == parent);
  };
  std::vector<int> dofs, own, pts;
  for (int d = kRootDofCount; d < pr.DofCount(); ++d) {
    if (!pr.free(d) || !near(SegmentOfDof(d))) continue;
    dofs.push_back(d);
    if (SegmentOfDof(d) == s) own.push_back(d);
  }
  for (int k = 0; k < static_cast<int>(pr.points().size()); ++k) {
    if (pr.HasTarget(k) && near(pr.points()[k].segment)) pts.push_back(k);
  }
  if (own.empty() || pts.empty()) return;
  std::vector<double> best = *x;
  pr.Minimise(&best, dofs, pts, kStartIterations);
  double best_cost = pr.Cost(best, dofs, pts);
  auto fits = [&] { return pr.Cost(best, {}, pts) < 1e-10 * static_cast<double>(pts.size()); };
  if (!fits()) GridSearch(pr, own, dofs, pts, *x, &best, &best_cost);
  // Rarely the parent's twist must change too: grid over both joints.
  if (!fits() && parent != 0) {
    std::vector<int> both = own;
    for (int d : dofs) {
      if (SegmentOfDof(d) == parent) both.push_back(d);
    }
    GridSearch(pr, both, dofs, pts, *x, &best, &best_cost);
  }
  *x = best;
}

}  // namespace

PointTargets MakeTargets(const BodyModel& model, const std::map<std::string, glm::dvec3>& by_name) {
  const std::vector<std::string> names = PointNames(model);
  PointTargets t(names.size());
  for (const auto& [name, p] : by_name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw InvalidArgument("unknown point name '" + name + "' for model '" + model.name + "'");
    t[it - names.begin()] = p;
  }
  return t;
}

IkResult SolveIk(const BodyModel& model, const PointTargets& targets, const Pose& initial, const IkOptions& options) {
  const std::vector<PointDef> points = PointDefs(model);
  if (targets.size() != points.size()) {
    throw InvalidArgument("IK: " + std::to_string(targets.size()) + " targets for " + std::to_string(points.size()) +
                          " points");
  }
  if (static_cast<int>(initial.dof.size()) != model.DofCount()) throw InvalidArgument("IK: initial pose size mismatch");
  if (!options.free.empty() && static_cast<int>(options.free.size()) != model.DofCount()) {
    throw InvalidArgument("IK: free mask size mismatch");
  }
  std::vector<int> all_points, all_dofs;
  for (int k = 0; k < static_cast<int>(targets.size()); ++k) {
    if (!targets[k]) continue;
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite((*targets[k])[i])) throw InvalidArgument("IK: target '" + points[k].name + "' is not finite");
    }
    all_points.push_back(k);
  }
  const Problem pr(model, targets, initial, options);
  for (int d = 0; d < model.DofCount(); ++d) {
    if (pr.free(d)) all_dofs.push_back(d);
  }
  std::vector<double> x = pr.x0();
  if (options.hierarchical_start) {
    StartRoot(pr, &x);
    for (int s : TopologicalOrder(model)) {
      if (s != 0) StartJoint(pr, model, s, &x);
    }
  }
  IkResult result;
  result.iterations = pr.Minimise(&x, all_dofs, all_points, options.max_iterations);
  // Polish with a 100 times weaker prior: removes most of the prior's pull on
  // the points (which can reach prior_weight * |x - initial| / 2 in nearly
  // singular directions) while staying in the regularised solution's basin.
  IkOptions weak = options;
  weak.prior_weight = options.prior_weight * 1e-2;
  const Problem polish(model, targets, initial, weak);
  result.iterations += polish.Minimise(&x, all_dofs, all_points, options.max_iterations);
  result.pose = pr.ToPose(x);
  result.pose = ClampToLimits(model, result.pose);  // guards rounding in the degree conversion
  const std::vector<glm::dvec3> p = JointCentres(model, result.pose);
  result.point_error.assign(points.size(), kNaN);
  double sum2 = 0.0;
  for (int k : all_points) {
    const double e = glm::length(p[k] - *targets[k]);
    result.point_error[k] = e;
    sum2 += e * e;
    result.max_error = std::max(result.max_error, e);
  }
  result.targets = static_cast<int>(all_points.size());
  result.rms_error = all_points.empty() ? 0.0 : std::sqrt(sum2 / static_cast<double>(all_points.size()));
  return result;
}

}  // namespace ellitrack::body
