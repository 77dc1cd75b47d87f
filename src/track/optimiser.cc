#include "track/optimiser.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "body/kinematics.h"
#include "core/error.h"
#include "track/moves.h"

namespace ellitrack::track {

std::vector<double> Objective::Evaluate(std::span<const body::Pose> poses, std::uint64_t segments, int level,
                                        const body::Pose* reference) {
  if (poses.empty()) return {};
  std::vector<double> out = DoEvaluate(poses, segments, level, reference);
  ++calls_;
  evaluations_ += static_cast<long>(poses.size());
  return out;
}

double PosePrior::Cost(const body::Pose& pose, int level) const {
  if (centre.size() != pose.dof.size() || weight.size() != pose.dof.size())
    throw InvalidArgument("pose prior: " + std::to_string(centre.size()) + " centre and " +
                          std::to_string(weight.size()) + " weight values for a pose of " +
                          std::to_string(pose.dof.size()) + " DoF");
  double sum = 0.0;
  for (std::size_t d = 0; d < centre.size(); ++d) {
    const double e = pose.dof[d] - centre[d];
    sum += weight[d] * e * e;
  }
  return std::ldexp(sum, -2 * level);
}

EngineObjective::EngineObjective(engine::Engine& engine, const body::BodyModel& model, const ScoreOptions& options)
    : Objective(model), engine_(engine), options_(options) {}

std::vector<double> EngineObjective::DoEvaluate(std::span<const body::Pose> poses, std::uint64_t segments,
                                                int level, const body::Pose* reference) {
  const bool incremental = options_.incremental && reference != nullptr;
  std::vector<Ellipsoid> ellipsoids;
  // Candidates near the reference take its unchanged segments' ellipsoids
  // (the same values: body/kinematics.h PoseEllipsoidsNear).
  std::vector<Rigid3> reference_transforms;
  std::vector<Ellipsoid> reference_ellipsoids;
  if (reference) {
    const body::KinematicState state = body::ComputeKinematics(model(), *reference);
    reference_ellipsoids = body::PoseEllipsoids(model(), state);
    reference_transforms = state.world_from_segment;
  }
  if (incremental) ellipsoids = reference_ellipsoids;
  for (const body::Pose& p : poses) {
    const std::vector<Ellipsoid> e =
        reference ? body::PoseEllipsoidsNear(model(), p, *reference, reference_transforms, reference_ellipsoids)
                  : body::PoseEllipsoids(model(), p);
    ellipsoids.insert(ellipsoids.end(), e.begin(), e.end());
  }
  engine::Batch batch;
  batch.num_candidates = static_cast<int>(poses.size() + (incremental ? 1 : 0));
  batch.ellipsoids = ellipsoids;
  batch.active_segments = segments;
  batch.level = level;
  batch.incremental = incremental;
  const std::vector<engine::ViewScore> scores = engine_.Score(batch);
  const std::size_t views = static_cast<std::size_t>(engine_.num_views());
  const std::size_t first = incremental ? 1 : 0;  // candidate 0 of the batch is the reference
  std::vector<double> out(poses.size(), 0.0);
  for (std::size_t c = 0; c < poses.size(); ++c) {
    for (std::size_t v = 0; v < views; ++v) {
      const engine::ViewScore& s = scores[(c + first) * views + v];
      out[c] += engine::Total(s, options_.weights);
      if (!options_.weights.background) out[c] -= options_.uncovered_cost * static_cast<double>(s.mask_pixels);
    }
    if (options_.prior) out[c] += options_.prior->Cost(poses[c], level);
  }
  return out;
}

namespace {

std::vector<body::Limits> LimitsOf(const body::BodyModel& model) { return body::DofLimits(model); }

// Per DoF of the model: whether the problem optimises it.
std::vector<bool> AllowedDofs(const SearchProblem& problem, const body::BodyModel& model) {
  std::vector<bool> allowed(static_cast<std::size_t>(model.DofCount()), false);
  for (int d : problem.dofs) allowed[static_cast<std::size_t>(d)] = true;
  return allowed;
}

// Runs `objective` on `poses`, updating the search's counters.
// The search's current pose is the reference for incremental scoring.
std::vector<double> Score(Objective& objective, const SearchProblem& problem, const std::vector<body::Pose>& poses,
                          SearchResult& result) {
  std::vector<double> s = objective.Evaluate(poses, problem.segments, problem.level, &result.pose);
  result.evaluations += static_cast<long>(poses.size());
  ++result.calls;
  return s;
}

void CheckProblem(const SearchProblem& problem, const body::Pose& start, const body::BodyModel& model) {
  if (problem.dofs.size() != problem.steps.size())
    throw InvalidArgument("search problem: " + std::to_string(problem.dofs.size()) + " DoF but " +
                          std::to_string(problem.steps.size()) + " steps");
  if (static_cast<int>(start.dof.size()) != model.DofCount())
    throw InvalidArgument("search start pose has " + std::to_string(start.dof.size()) + " DoF; the model has " +
                          std::to_string(model.DofCount()));
  for (std::size_t i = 0; i < problem.dofs.size(); ++i) {
    if (problem.dofs[i] < 0 || problem.dofs[i] >= model.DofCount())
      throw InvalidArgument("search problem: DoF index " + std::to_string(problem.dofs[i]) + " out of range");
    if (!(problem.steps[i] > 0)) throw InvalidArgument("search problem: steps must be > 0");
  }
}

// `to` moved on by its step from `from` (2 to - from), each DoF clamped into its limits.
body::Pose Extended(const body::Pose& to, const body::Pose& from, const SearchProblem& problem,
                    const std::vector<body::Limits>& limits) {
  body::Pose out = to;
  for (int d : problem.dofs) {
    const std::size_t k = static_cast<std::size_t>(d);
    out.dof[k] = limits[k].Clamp(2 * to.dof[k] - from.dof[k]);
  }
  return out;
}

}  // namespace

SearchResult PatternSearch(Objective& objective, const SearchProblem& problem, const body::Pose& start,
                           const PatternOptions& options) {
  const body::BodyModel& model = objective.model();
  CheckProblem(problem, start, model);
  const std::vector<body::Limits> limits = LimitsOf(model);
  const std::size_t n = problem.dofs.size();
  SearchResult result;
  result.pose = body::ClampToLimits(model, start);
  result.score = std::numeric_limits<double>::infinity();
  bool have_centre = false;
  double scale = 1.0;
  // Extra candidates carried into the next batch (options.accelerate).
  std::vector<body::Pose> extra;
  auto moved = [&](const body::Pose& from, std::size_t i, double si) {
    body::Pose p = from;
    const std::size_t d = static_cast<std::size_t>(problem.dofs[i]);
    p.dof[d] = limits[d].Clamp(p.dof[d] + si);
    return p;
  };
  while (scale >= options.min_step_scale - 1e-12 && result.evaluations < problem.max_evaluations) {
    // Layout of the batch: [centre (first iteration only)] [+-step per DoF]
    // [pairs] [extra].
    std::vector<body::Pose> cands;
    std::vector<std::pair<std::size_t, double>> single;  // (DoF entry, signed step) per candidate
    auto push = [&](body::Pose p, std::size_t i, double si) {
      if (p.dof == result.pose.dof) return;
      cands.push_back(std::move(p));
      single.emplace_back(i, si);
    };
    if (!have_centre) {
      cands.push_back(result.pose);
      single.emplace_back(n, 0.0);
    }
    for (std::size_t i = 0; i < n; ++i)
      for (double sign : {1.0, -1.0}) push(moved(result.pose, i, sign * problem.steps[i] * scale), i, sign * problem.steps[i] * scale);
    if (options.pairs)
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
          for (double a : {1.0, -1.0})
            for (double b : {1.0, -1.0})
              push(moved(moved(result.pose, i, a * problem.steps[i] * scale), j, b * problem.steps[j] * scale), n, 0.0);
    for (body::Pose& p : extra) push(std::move(p), n, 0.0);
    extra.clear();
    if (cands.empty()) break;  // every DoF pinned by its limits and the centre known
    const std::vector<double> scores = Score(objective, problem, cands, result);
    std::size_t first = 0;
    if (!have_centre) {
      result.score = scores[0];
      have_centre = true;
      first = 1;
    }
    std::size_t best = cands.size();
    double best_score = result.score;
    for (std::size_t c = first; c < cands.size(); ++c)
      if (scores[c] < best_score) best_score = scores[c], best = c;
    if (best == cands.size()) {
      scale *= options.shrink;
      continue;
    }
    if (options.pattern_moves || options.accelerate) {
      // The sum of every improving single move (the better sign per DoF),
      // and the repeat of the move just made (the pattern move).
      std::vector<double> gain(n, 0.0), step(n, 0.0);
      for (std::size_t c = first; c < cands.size(); ++c) {
        const auto [i, si] = single[c];
        if (i < n && scores[c] < result.score && result.score - scores[c] > gain[i])
          gain[i] = result.score - scores[c], step[i] = si;
      }
      body::Pose combined = result.pose;
      int improving = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (step[i] != 0.0) combined = moved(combined, i, step[i]), ++improving;
      body::Pose repeat = Extended(cands[best], result.pose, problem, limits);
      if (options.pattern_moves) {
        // Hooke-Jeeves pattern moves, scored at once instead of riding along
        // in the next pattern batch: the repeat and the sum in one small
        // batch, then, while the best point improves, its step repeated.
        body::Pose from = result.pose;  // the point the current best stepped from
        body::Pose at = std::move(cands[best]);
        std::vector<body::Pose> tries = {std::move(repeat)};
        if (improving > 1) tries.push_back(std::move(combined));
        bool first_try = true;
        while (result.evaluations < problem.max_evaluations) {
          std::vector<body::Pose> fresh;
          std::vector<bool> from_centre;  // the try is the sum, a step from the centre
          for (std::size_t k = 0; k < tries.size(); ++k)
            if (tries[k].dof != at.dof && tries[k].dof != from.dof) {
              fresh.push_back(std::move(tries[k]));
              from_centre.push_back(first_try && k == 1);
            }
          if (fresh.empty()) break;
          const std::vector<double> s2 = Score(objective, problem, fresh, result);
          std::size_t b = fresh.size();
          for (std::size_t k = 0; k < fresh.size(); ++k)
            if (s2[k] < best_score) best_score = s2[k], b = k;
          if (b == fresh.size()) break;
          from = from_centre[b] ? result.pose : at;
          at = std::move(fresh[b]);
          first_try = false;
          tries = {Extended(at, from, problem, limits)};
        }
        result.pose = std::move(at);
        result.score = best_score;
        continue;
      }
      extra.push_back(std::move(repeat));
      if (improving > 1) extra.push_back(std::move(combined));
    }
    result.pose = std::move(cands[best]);
    result.score = best_score;
  }
  if (!have_centre) result.score = Score(objective, problem, {result.pose}, result)[0];
  return result;
}

std::optional<double> ParabolaVertex(const std::array<double, 3>& x, const std::array<double, 3>& f) {
  const double d0 = x[1] - x[0], d2 = x[1] - x[2];
  if (!(d0 > 0) || !(d2 < 0)) return std::nullopt;
  const double num = d0 * d0 * (f[1] - f[2]) - d2 * d2 * (f[1] - f[0]);
  const double den = d0 * (f[1] - f[2]) - d2 * (f[1] - f[0]);
  // Strictly convex iff the slope increases from [x0, x1] to [x1, x2].
  const double curvature = (f[2] - f[1]) / -d2 - (f[1] - f[0]) / d0;
  if (!(curvature > 0) || den == 0) return std::nullopt;
  const double v = x[1] - 0.5 * num / den;
  if (!(v > x[0] && v < x[2])) return std::nullopt;
  return v;
}

SearchResult SingleVariableSearch(Objective& objective, const SearchProblem& problem, const body::Pose& start,
                                  const SingleOptions& options) {
  const body::BodyModel& model = objective.model();
  CheckProblem(problem, start, model);
  const std::vector<body::Limits> limits = LimitsOf(model);
  const IsolatedMoves isolated(model);
  const AimedMoves aimed(model);
  const std::vector<bool> allowed = AllowedDofs(problem, model);
  SearchResult result;
  result.pose = body::ClampToLimits(model, start);
  result.score = Score(objective, problem, {result.pose}, result)[0];
  // Directions: each DoF (plain), then, with options.isolated, the isolated
  // move of each DoF that has one, then with options.aimed the aimed moves
  // (moves.h).
  enum class Kind { kPlain, kIsolated, kAimed };
  struct Direction {
    std::size_t entry;
    Kind kind;
  };
  std::vector<Direction> directions;
  for (std::size_t i = 0; i < problem.dofs.size(); ++i) directions.push_back({i, Kind::kPlain});
  if (options.isolated)
    for (std::size_t i = 0; i < problem.dofs.size(); ++i)
      if (isolated.Applicable(problem.dofs[i], allowed)) directions.push_back({i, Kind::kIsolated});
  if (options.aimed)
    for (std::size_t i = 0; i < problem.dofs.size(); ++i)
      if (aimed.Applicable(problem.dofs[i], allowed)) directions.push_back({i, Kind::kAimed});
  for (const Direction& dir : directions) {
    if (result.evaluations >= problem.max_evaluations) break;
    const std::size_t d = static_cast<std::size_t>(problem.dofs[dir.entry]);
    const double s = problem.steps[dir.entry];
    const body::Pose base = result.pose;
    // The pose at offset t along the direction; nullopt outside the limits.
    auto at = [&](double t) -> std::optional<body::Pose> {
      if (dir.kind == Kind::kIsolated) return isolated.Move(base, static_cast<int>(d), t);
      if (dir.kind == Kind::kAimed) return aimed.Move(base, static_cast<int>(d), t);
      body::Pose p = base;
      p.dof[d] = limits[d].Clamp(base.dof[d] + t);
      return p;
    };
    // Offset of a pose from `base` along the direction (clamping may shorten it).
    auto offset_of = [&](const body::Pose& p) { return p.dof[d] - base.dof[d]; };
    // Probed offsets and their scores, the base included.
    std::vector<std::pair<double, double>> probes = {{0.0, result.score}};
    std::vector<body::Pose> probe_poses = {base};
    auto known = [&](double t) {
      return std::any_of(probes.begin(), probes.end(), [&](const auto& p) { return p.first == t; });
    };
    auto probe = [&](const std::vector<double>& offsets, double from) {
      std::vector<double> values;
      std::vector<body::Pose> poses;
      for (double o : offsets) {
        std::optional<body::Pose> p = at(from + o);
        if (!p) continue;
        const double t = offset_of(*p);
        if (known(t) || std::find(values.begin(), values.end(), t) != values.end()) continue;
        values.push_back(t);
        poses.push_back(std::move(*p));
      }
      if (poses.empty()) return;
      const std::vector<double> sc = Score(objective, problem, poses, result);
      for (std::size_t k = 0; k < values.size(); ++k) {
        probes.emplace_back(values[k], sc[k]);
        probe_poses.push_back(std::move(poses[k]));
      }
    };
    auto best_probe = [&]() {
      std::size_t b = 0;
      for (std::size_t k = 1; k < probes.size(); ++k)
        if (probes[k].second < probes[b].second) b = k;
      return b;
    };
    probe({-2 * s, -s, s, 2 * s}, 0.0);
    // Keep stepping while the best probe is the outermost one on its side.
    for (;;) {
      if (result.evaluations >= problem.max_evaluations) break;
      const double bv = probes[best_probe()].first;
      bool lowest = true, highest = true;
      for (const auto& p : probes) lowest = lowest && p.first >= bv, highest = highest && p.first <= bv;
      const std::size_t before = probes.size();
      if (lowest) probe({-s, -2 * s}, bv);
      else if (highest) probe({s, 2 * s}, bv);
      if (probes.size() == before) break;
    }
    std::size_t best = best_probe();
    // The parabola through the best probe and its neighbours (by offset).
    std::vector<std::size_t> order(probes.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return probes[a].first < probes[b].first; });
    const std::size_t pos = static_cast<std::size_t>(std::find(order.begin(), order.end(), best) - order.begin());
    if (pos > 0 && pos + 1 < order.size()) {
      const auto& lo = probes[order[pos - 1]];
      const auto& mid = probes[order[pos]];
      const auto& hi = probes[order[pos + 1]];
      const std::optional<double> vertex =
          ParabolaVertex({lo.first, mid.first, hi.first}, {lo.second, mid.second, hi.second});
      if (vertex && !known(*vertex)) {
        if (std::optional<body::Pose> p = at(*vertex)) {
          const double sc = Score(objective, problem, {*p}, result)[0];
          if (sc < probes[best].second) {
            probes.emplace_back(offset_of(*p), sc);
            probe_poses.push_back(std::move(*p));
            best = probes.size() - 1;
          }
        }
      }
    }
    result.pose = std::move(probe_poses[best]);
    result.score = probes[best].second;
  }
  return result;
}

}  // namespace ellitrack::track
