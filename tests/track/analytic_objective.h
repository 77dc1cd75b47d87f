// Analytic objectives for the optimiser and sensitivity tests: exact
// answers, no engine. Poses in metres / degrees (body/model.h layout).
#pragma once

#include <cstddef>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "body/kinematics.h"
#include "body/model.h"
#include "track/optimiser.h"

namespace ellitrack::track::testing {

// f(p) = sum_d w_d (p_d - c_d)^2 over the DoF listed, recording every batch
// and failing on a pose outside the limits.
class Quadratic final : public Objective {
 public:
  Quadratic(const body::BodyModel& model, std::vector<int> dofs, std::vector<double> centre, std::vector<double> w)
      : Objective(model), dofs_(std::move(dofs)), centre_(std::move(centre)), w_(std::move(w)) {}
  std::vector<std::size_t> batch_sizes;
  bool out_of_limits = false;

 protected:
  std::vector<double> DoEvaluate(std::span<const body::Pose> poses, std::uint64_t, int, const body::Pose*) override {
    batch_sizes.push_back(poses.size());
    std::vector<double> out;
    for (const body::Pose& p : poses) {
      if (!body::LimitViolations(model(), p).empty()) out_of_limits = true;
      double f = 0;
      for (std::size_t i = 0; i < dofs_.size(); ++i) {
        const double e = p.dof[static_cast<std::size_t>(dofs_[i])] - centre_[i];
        f += w_[i] * e * e;
      }
      out.push_back(f);
    }
    return out;
  }

 private:
  std::vector<int> dofs_;
  std::vector<double> centre_, w_;
};

// What the images of a body fix, with exact answers: every joint centre
// (1 per mm^2) and the world orientation of every segment but the `round`
// ones (a round segment's turn about its own axis is invisible). Zero at
// `target`'s world pose; counts the batches. Borrows the model.
class WorldPose final : public Objective {
 public:
  WorldPose(const body::BodyModel& model, const body::Pose& target, std::set<std::string> round = {})
      : Objective(model), target_(body::SegmentTransforms(model, target)),
        centres_(body::JointCentres(model, target)), round_(std::move(round)) {}
  int batches = 0;

 protected:
  std::vector<double> DoEvaluate(std::span<const body::Pose> poses, std::uint64_t, int, const body::Pose*) override {
    ++batches;
    std::vector<double> out;
    for (const body::Pose& p : poses) {
      const std::vector<Rigid3> t = body::SegmentTransforms(model(), p);
      const std::vector<glm::dvec3> c = body::JointCentres(model(), p);
      double f = 0;
      for (std::size_t j = 0; j < c.size(); ++j) f += 1e6 * glm::dot(c[j] - centres_[j], c[j] - centres_[j]);
      for (std::size_t s = 0; s < t.size(); ++s) {
        if (round_.count(model().segments[s].name)) continue;
        const glm::dmat3 d = t[s].rotation - target_[s].rotation;
        for (int i = 0; i < 3; ++i) f += 1e4 * glm::dot(d[i], d[i]);
      }
      out.push_back(f);
    }
    return out;
  }

 private:
  std::vector<Rigid3> target_;
  std::vector<glm::dvec3> centres_;
  std::set<std::string> round_;
};

}  // namespace ellitrack::track::testing
