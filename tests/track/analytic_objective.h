// Analytic objectives for the optimiser and sensitivity tests: exact
// answers, no engine. Poses in metres / degrees (body/model.h layout).
#pragma once

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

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

}  // namespace ellitrack::track::testing
