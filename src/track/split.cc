#include "track/split.h"

#include <cmath>
#include <limits>

#include "track/prediction.h"

namespace ellitrack::track {

double SplitCost(const LongAxisSplit& split, const body::Pose& pose) {
  double cost = 0.0;
  for (const auto& [dof, weight] : split.zero) {
    const double a = pose.dof[static_cast<std::size_t>(dof)];
    cost += weight * a * a;
  }
  return cost;
}

std::optional<double> BestSplitTurn(const AimedMoves& aimed, const LongAxisSplit& split, const body::Pose& pose,
                                    int dof) {
  const double current = SplitCost(split, pose);
  auto cost_at = [&](double turn) -> std::optional<double> {
    if (turn == 0.0) return current;
    const std::optional<body::Pose> moved = aimed.Move(pose, dof, turn);
    if (!moved) return std::nullopt;
    return SplitCost(split, *moved);
  };
  // A 1-degree grid (the cost is smooth in the turn but need not have one
  // minimum over +-90 degrees), then golden-section search around its best.
  double best_turn = 0.0, best_cost = current;
  const int steps = static_cast<int>(std::floor(split.range_deg));
  for (int i = -steps; i <= steps; ++i) {
    const std::optional<double> c = cost_at(i);
    if (c && *c < best_cost) {
      best_cost = *c;
      best_turn = i;
    }
  }
  if (best_turn == 0.0) return std::nullopt;
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = best_turn - 1.0, hi = best_turn + 1.0;
  auto bounded = [&](double turn) {
    const std::optional<double> c = std::fabs(turn) <= split.range_deg ? cost_at(turn) : std::nullopt;
    return c ? *c : std::numeric_limits<double>::infinity();
  };
  double a = hi - phi * (hi - lo), b = lo + phi * (hi - lo);
  double fa = bounded(a), fb = bounded(b);
  while (hi - lo > 0.01) {
    if (fa < fb) {
      hi = b;
      b = a;
      fb = fa;
      a = hi - phi * (hi - lo);
      fa = bounded(a);
    } else {
      lo = a;
      a = b;
      fa = fb;
      b = lo + phi * (hi - lo);
      fb = bounded(b);
    }
  }
  const double refined = 0.5 * (lo + hi), refined_cost = bounded(refined);
  if (refined_cost < best_cost) {
    best_turn = refined;
    best_cost = refined_cost;
  }
  if (best_cost >= current - 1e-6) return std::nullopt;
  return best_turn;
}

SplitResult SplitLongAxis(Objective& objective, const body::BodyModel& model, const LongAxisSplit& split,
                          const std::vector<bool>& free, const body::Pose& pose, double score,
                          std::uint64_t segments) {
  const AimedMoves aimed(model);
  SplitResult out{pose, score, 0};
  std::vector<int> turns;
  for (int dof : split.turns)
    if (free[static_cast<std::size_t>(dof)] && aimed.Applicable(dof, free)) turns.push_back(dof);
  for (int sweep = 0; sweep < 4; ++sweep) {
    bool moved = false;
    for (int dof : turns) {
      const std::optional<double> turn = BestSplitTurn(aimed, split, out.pose, dof);
      if (!turn) continue;
      // The whole turn first: where the images do not see it, all three
      // score the same; where they do, a part of it may still be free.
      std::vector<body::Pose> candidates;
      const double current_cost = SplitCost(split, out.pose);
      for (double part : {1.0, 0.5, 0.25})
        if (std::optional<body::Pose> p = aimed.Move(out.pose, dof, part * *turn);
            p && SplitCost(split, *p) < current_cost)
          candidates.push_back(*p);
      if (candidates.empty()) continue;
      const std::vector<double> scores = objective.Evaluate(candidates, segments, 0, &out.pose);
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (scores[i] <= out.score + split.tolerance) {
          out.pose = candidates[i];
          out.score = scores[i];
          ++out.turns_kept;
          moved = std::fabs(*turn) > 0.05 || moved;
          break;
        }
      }
    }
    if (!moved) break;
  }
  return out;
}

LongAxisSplit DefaultSplit(const body::BodyModel& model) {
  LongAxisSplit split;
  const char* sides[] = {"l_", "r_"};
  auto angle = [&](const std::string& segment, int which) {
    const int s = model.FindSegment(segment);
    return s > 0 ? body::JointDofIndex(s) + which : -1;
  };
  constexpr int kAbduction = 1, kRotation = 2;
  split.turns = LimbTurnDofs(model);
  if (split.turns.empty()) return {};
  for (const char* side : sides) {
    const std::string s = side;
    split.zero.push_back({angle(s + "forearm", kAbduction), 1.0});  // elbow: a hinge
    split.zero.push_back({angle(s + "hand", kRotation), 1.0});      // wrist: pronation is the forearm's
    split.zero.push_back({angle(s + "shank", kAbduction), 1.0});    // knee: a hinge
    split.zero.push_back({angle(s + "shank", kRotation), 0.01});    // knee: rotates only when flexed
    split.zero.push_back({angle(s + "foot", kRotation), 1.0});
  }
  for (int d : split.turns)
    if (d < 0) return {};
  for (const auto& z : split.zero)
    if (z.first < 0) return {};
  return split;
}

}  // namespace ellitrack::track
