#include "track/optimiser.h"

#include <cmath>

#include <catch2/catch.hpp>

#include "body/kinematics.h"
#include "core/error.h"
#include "analytic_objective.h"
#include "synthetic_sequence.h"

namespace ellitrack::track {
namespace {

using testing::AdultModel;
using testing::Quadratic;

int Dof(const char* name) { return body::FindDof(AdultModel(), name); }

SearchProblem Problem(std::vector<int> dofs, double step) {
  SearchProblem p;
  p.steps.assign(dofs.size(), step);
  p.dofs = std::move(dofs);
  return p;
}

TEST_CASE("parabola vertex: exact on a parabola, refused when not convex") {
  auto f = [](double x) { return 3.0 * (x - 1.3) * (x - 1.3) + 2.0; };
  const auto v = ParabolaVertex({0.0, 1.0, 3.0}, {f(0.0), f(1.0), f(3.0)});
  REQUIRE(v);
  CHECK(*v == Approx(1.3).epsilon(1e-12));
  CHECK_FALSE(ParabolaVertex({0.0, 1.0, 2.0}, {1.0, 2.0, 1.0}));  // concave
  CHECK_FALSE(ParabolaVertex({0.0, 1.0, 2.0}, {1.0, 1.0, 1.0}));  // flat
  CHECK_FALSE(ParabolaVertex({0.0, 1.0, 2.0}, {3.0, 2.0, 1.0}));  // monotone: vertex outside
  CHECK_FALSE(ParabolaVertex({1.0, 1.0, 2.0}, {2.0, 1.0, 2.0}));  // degenerate abscissae
}

TEST_CASE("pattern search: one batch per pattern, converges to the step it stops at") {
  const body::BodyModel& model = AdultModel();
  const std::vector<int> dofs = {Dof("root_somersault"), Dof("root_twist"), Dof("l_shoulder_abduction")};
  // Correlated bowl is not needed here: an axis-aligned one with unequal weights.
  Quadratic q(model, dofs, {10.3, -7.1, 42.6}, {1.0, 2.0, 0.5});
  const SearchProblem problem = Problem(dofs, 8.0);
  PatternOptions options;
  options.min_step_scale = 1.0 / 16;
  // pattern_moves off (the default): the extra candidates ride along in the next batch
  const SearchResult r = PatternSearch(q, problem, body::ZeroPose(model), options);
  // The last step tried is 8/16 = 0.5 deg: every DoF within half a step of the centre.
  CHECK(std::abs(r.pose.dof[static_cast<std::size_t>(dofs[0])] - 10.3) <= 0.25 + 1e-9);
  CHECK(std::abs(r.pose.dof[static_cast<std::size_t>(dofs[1])] + 7.1) <= 0.25 + 1e-9);
  CHECK(std::abs(r.pose.dof[static_cast<std::size_t>(dofs[2])] - 42.6) <= 0.25 + 1e-9);
  CHECK(r.calls == static_cast<long>(q.batch_sizes.size()));
  CHECK(q.calls() == r.calls);
  CHECK(q.evaluations() == r.evaluations);
  REQUIRE(!q.batch_sizes.empty());
  CHECK(q.batch_sizes[0] == 1 + 6);  // the centre and +-step on 3 DoF
  for (std::size_t b = 1; b < q.batch_sizes.size(); ++b) {
    CHECK(q.batch_sizes[b] >= 6);
    CHECK(q.batch_sizes[b] <= 8);  // + the repeated move and the combined move
  }

  SECTION("pairs add the 4 diagonal moves of each pair to the batch") {
    Quadratic qp(model, dofs, {10.3, -7.1, 42.6}, {1.0, 2.0, 0.5});
    options.pairs = true;
    options.accelerate = false;
    PatternSearch(qp, problem, body::ZeroPose(model), options);
    CHECK(qp.batch_sizes[0] == 1 + 6 + 12);
    for (std::size_t b = 1; b < qp.batch_sizes.size(); ++b) CHECK(qp.batch_sizes[b] == 18);
  }
  SECTION("the evaluation budget stops it (overrunning by at most one batch)") {
    Quadratic qb(model, dofs, {10.3, -7.1, 42.6}, {1.0, 2.0, 0.5});
    SearchProblem small = problem;
    small.max_evaluations = 20;
    const SearchResult rb = PatternSearch(qb, small, body::ZeroPose(model), options);
    CHECK(rb.evaluations >= 20);
    CHECK(rb.evaluations < 20 + 8);
  }
}

TEST_CASE("pattern search with pattern moves: a long step costs one-candidate batches") {
  const body::BodyModel& model = AdultModel();
  const std::vector<int> one = {Dof("root_somersault")};
  Quadratic q(model, one, {40.0}, {1.0});
  PatternOptions options;
  options.pattern_moves = true;
  const SearchResult r = PatternSearch(q, Problem(one, 8.0), body::ZeroPose(model), options);
  // [0, +-8] -> 8; then the step repeated while it improves: 16, 24, 32, 40,
  // 48 (worse); then +-8, +-4, +-2 around 40 find nothing and the step falls
  // below a quarter.
  CHECK(r.pose.dof[static_cast<std::size_t>(one[0])] == 40.0);
  CHECK(q.batch_sizes == std::vector<std::size_t>{3, 1, 1, 1, 1, 1, 2, 2, 2});
  CHECK(r.evaluations == 14);

  // The same bowl as the test above: the same end point within half the last
  // step, in fewer evaluations than with the moves carried into the next batch.
  const std::vector<int> dofs = {Dof("root_somersault"), Dof("root_twist"), Dof("l_shoulder_abduction")};
  const SearchProblem problem = Problem(dofs, 8.0);
  options.min_step_scale = 1.0 / 16;
  Quadratic with(model, dofs, {10.3, -7.1, 42.6}, {1.0, 2.0, 0.5});
  const SearchResult rw = PatternSearch(with, problem, body::ZeroPose(model), options);
  options.pattern_moves = false;
  Quadratic without(model, dofs, {10.3, -7.1, 42.6}, {1.0, 2.0, 0.5});
  const SearchResult ro = PatternSearch(without, problem, body::ZeroPose(model), options);
  const std::vector<double> centre = {10.3, -7.1, 42.6};
  for (std::size_t i = 0; i < dofs.size(); ++i)
    CHECK(std::abs(rw.pose.dof[static_cast<std::size_t>(dofs[i])] - centre[i]) <= 0.25 + 1e-9);
  CHECK(rw.evaluations < ro.evaluations);
  for (std::size_t b = 1; b < with.batch_sizes.size(); ++b)  // a pattern (+-step on 3 DoF) or the moves
    CHECK((with.batch_sizes[b] == 6 || with.batch_sizes[b] <= 2));
  CHECK_FALSE(with.out_of_limits);
}

TEST_CASE("single-variable search with the parabola finds a quadratic's minimum") {
  const body::BodyModel& model = AdultModel();
  const std::vector<int> dofs = {Dof("root_x"), Dof("l_hip_flexion")};
  Quadratic q(model, dofs, {0.137, 23.4}, {1e4, 1.0});
  SearchProblem problem = Problem(dofs, 2.0);
  problem.steps[0] = 0.02;
  const SearchResult r = SingleVariableSearch(q, problem, body::ZeroPose(model));
  CHECK(r.pose.dof[static_cast<std::size_t>(dofs[0])] == Approx(0.137).margin(1e-9));
  CHECK(r.pose.dof[static_cast<std::size_t>(dofs[1])] == Approx(23.4).margin(1e-9));
  CHECK(r.score == Approx(0.0).margin(1e-12));
  CHECK(q.calls() == r.calls);
}

TEST_CASE("limits are respected: a minimum beyond a limit ends at the limit") {
  const body::BodyModel& model = AdultModel();
  const int elbow = Dof("l_elbow_flexion");  // limits [0, 150]
  const int knee = Dof("r_knee_flexion");
  const std::vector<int> dofs = {elbow, knee};
  body::Pose start = body::ZeroPose(model);
  start.dof[static_cast<std::size_t>(elbow)] = 5.0;
  start.dof[static_cast<std::size_t>(knee)] = 140.0;
  for (int method = 0; method < 2; ++method) {
    Quadratic q(model, dofs, {-20.0, 170.0}, {1.0, 1.0});
    const SearchProblem problem = Problem(dofs, 4.0);
    const SearchResult r = method == 0 ? PatternSearch(q, problem, start, {}) : SingleVariableSearch(q, problem, start);
    INFO("method " << method);
    CHECK_FALSE(q.out_of_limits);
    CHECK(r.pose.dof[static_cast<std::size_t>(elbow)] == 0.0);
    CHECK(r.pose.dof[static_cast<std::size_t>(knee)] == 150.0);
  }
}

TEST_CASE("engine objective: sum over views of Total, minus the uncovered cost per mask pixel") {
  const body::BodyModel& model = AdultModel();
  const testing::SyntheticSequence seq = testing::MakeSequence(1, 64, 48);
  engine::CpuEngine cpu;
  cpu.SetScene(seq.views, seq.lighting);
  cpu.SetImages(seq.Images(0));
  const body::Pose poses[] = {seq.truth[0], testing::PerturbedStart(model)};
  std::vector<Ellipsoid> all;
  for (const body::Pose& p : poses) {
    const auto e = body::PoseEllipsoids(model, p);
    all.insert(all.end(), e.begin(), e.end());
  }
  const std::uint64_t torso = 0b111;
  engine::Batch batch{2, all, torso, 1, true};
  const auto scores = cpu.Score(batch);
  for (bool background : {false, true}) {
    ScoreOptions options;
    options.weights.background = background;
    options.uncovered_cost = 0.7;
    EngineObjective objective(cpu, model, options);
    const std::vector<double> got = objective.Evaluate(poses, torso, 1);
    REQUIRE(got.size() == 2);
    for (std::size_t c = 0; c < 2; ++c) {
      double want = 0;
      for (std::size_t v = 0; v < 3; ++v) {
        const engine::ViewScore& s = scores[c * 3 + v];
        want += engine::Total(s, options.weights) - (background ? 0.0 : 0.7 * static_cast<double>(s.mask_pixels));
      }
      CHECK(got[c] == Approx(want).epsilon(1e-12));
    }
    CHECK(objective.calls() == 1);
    CHECK(objective.evaluations() == 2);
  }
}

TEST_CASE("pose prior: a weighted squared distance, scaled by 4^-level, added to the engine objective's scores") {
  const body::BodyModel& model = AdultModel();
  body::Pose centre = body::ZeroPose(model), p = centre;
  PosePrior prior{centre.dof, std::vector<double>(centre.dof.size(), 0.0)};
  prior.weight[0] = 2.0;  // root_x
  prior.weight[10] = 0.5;
  p.dof[0] = 0.5;
  p.dof[10] = -4.0;
  p.dof[20] = 100.0;  // weight 0: free
  CHECK(prior.Cost(p) == 2.0 * 0.25 + 0.5 * 16.0);
  CHECK(prior.Cost(p, 1) == prior.Cost(p) / 4);
  CHECK(prior.Cost(p, 2) == prior.Cost(p) / 16);
  CHECK(prior.Cost(centre) == 0.0);
  CHECK_THROWS_AS(prior.Cost(body::Pose{{1.0}}), InvalidArgument);

  const testing::SyntheticSequence seq = testing::MakeSequence(1, 64, 48);
  engine::CpuEngine cpu;
  cpu.SetScene(seq.views, seq.lighting);
  cpu.SetImages(seq.Images(0));
  const body::Pose poses[] = {seq.truth[0], testing::PerturbedStart(model)};
  ScoreOptions plain;
  ScoreOptions pulled = plain;
  pulled.prior = PosePrior{seq.truth[0].dof, std::vector<double>(centre.dof.size(), 3.0)};
  EngineObjective a(cpu, model, plain), b(cpu, model, pulled);
  for (int level : {0, 1}) {
    const std::vector<double> without = a.Evaluate(poses, ~std::uint64_t{0}, level);
    const std::vector<double> with = b.Evaluate(poses, ~std::uint64_t{0}, level);
    CHECK(with[0] == without[0]);  // at the centre
    CHECK(with[1] == Approx(without[1] + pulled.prior->Cost(poses[1], level)).epsilon(1e-12));
    CHECK(pulled.prior->Cost(poses[1], level) > 0);
  }
}

}  // namespace
}  // namespace ellitrack::track

namespace ellitrack::track {
namespace {

// f = (twist - 10)^2 + 100 (twist + lumbar_rotation)^2: the pelvis must turn
// 10 deg while the abdomen above it stays put (at the zero pose the two DoF
// turn about the same vertical axis): one isolated move of root_twist.
class CoupledTwist final : public Objective {
 public:
  explicit CoupledTwist(const body::BodyModel& model)
      : Objective(model), twist_(body::FindDof(model, "root_twist")), lumbar_(body::FindDof(model, "lumbar_rotation")) {}

 protected:
  std::vector<double> DoEvaluate(std::span<const body::Pose> poses, std::uint64_t, int, const body::Pose*) override {
    std::vector<double> out;
    for (const body::Pose& p : poses) {
      const double t = p.dof[static_cast<std::size_t>(twist_)], l = p.dof[static_cast<std::size_t>(lumbar_)];
      out.push_back((t - 10) * (t - 10) + 100 * (t + l) * (t + l));
    }
    return out;
  }

 private:
  int twist_, lumbar_;
};

TEST_CASE("single-variable search with isolated moves follows a coupled valley the plain one cannot") {
  const body::BodyModel& model = testing::AdultModel();
  SearchProblem problem;
  // root_twist, then the joints of the pelvis's children (an isolated move
  // re-solves them): the lumbar joint and both hips.
  problem.dofs = {body::FindDof(model, "root_twist")};
  for (const char* joint : {"lumbar", "l_hip", "r_hip"})
    for (const char* angle : {"_flexion", "_abduction", "_rotation"})
      problem.dofs.push_back(body::FindDof(model, std::string(joint) + angle));
  problem.steps.assign(problem.dofs.size(), 2.0);
  const body::Pose start = body::ZeroPose(model);
  CoupledTwist plain_objective(model), isolated_objective(model);
  const SearchResult plain = SingleVariableSearch(plain_objective, problem, start);
  const SearchResult isolated = SingleVariableSearch(isolated_objective, problem, start, SingleOptions{true});
  const std::size_t twist = static_cast<std::size_t>(problem.dofs[0]);
  INFO("twist: plain " << plain.pose.dof[twist] << ", isolated " << isolated.pose.dof[twist]);
  CHECK(std::abs(isolated.pose.dof[twist] - 10.0) < 0.5);
  CHECK(std::abs(plain.pose.dof[twist] - 10.0) > 5.0);
  CHECK(isolated.score < plain.score);
}

// f = (twist - 10)^2 + 1e6 sum |p - p0|^2 over the knees, ankles and toes
// (m^2): the pelvis must turn 10 deg while the legs' distal points stay
// where they are, which a plain twist (the legs turn with it) or an isolated
// one (they are carried sideways with the hip centres) does not give: one
// aimed move of root_twist.
class TwistWithLegsPlanted final : public Objective {
 public:
  TwistWithLegsPlanted(const body::BodyModel& model, const body::Pose& start)
      : Objective(model), twist_(body::FindDof(model, "root_twist")) {
    const std::vector<body::PointDef> defs = body::PointDefs(model);
    for (std::size_t i = 0; i < defs.size(); ++i)
      for (const char* name : {"l_knee", "r_knee", "l_ankle", "r_ankle", "l_foot_tip", "r_foot_tip"})
        if (defs[i].name == name) points_.push_back(i);
    planted_ = body::JointCentres(model, start);
  }

 protected:
  std::vector<double> DoEvaluate(std::span<const body::Pose> poses, std::uint64_t, int, const body::Pose*) override {
    std::vector<double> out;
    for (const body::Pose& p : poses) {
      const double t = p.dof[static_cast<std::size_t>(twist_)];
      const std::vector<glm::dvec3> now = body::JointCentres(model(), p);
      double f = (t - 10) * (t - 10);
      for (std::size_t i : points_) f += 1e6 * glm::dot(now[i] - planted_[i], now[i] - planted_[i]);
      out.push_back(f);
    }
    return out;
  }

 private:
  int twist_;
  std::vector<std::size_t> points_;
  std::vector<glm::dvec3> planted_;
};

TEST_CASE("single-variable search with aimed moves turns the pelvis with the legs planted") {
  const body::BodyModel& model = testing::AdultModel();
  body::Pose start = body::ZeroPose(model);
  start.dof[2] = 1.0;
  for (const char* knee : {"l_knee_flexion", "r_knee_flexion"}) start.dof[static_cast<std::size_t>(body::FindDof(model, knee))] = 20.0;
  SearchProblem problem;
  for (int d = 3; d < model.DofCount(); ++d) problem.dofs.push_back(d);  // every angle (aimed moves re-solve the legs)
  problem.steps.assign(problem.dofs.size(), 2.0);
  TwistWithLegsPlanted plain_objective(model, start), isolated_objective(model, start), aimed_objective(model, start);
  const SearchResult plain = SingleVariableSearch(plain_objective, problem, start);
  const SearchResult isolated = SingleVariableSearch(isolated_objective, problem, start, SingleOptions{true, false});
  const SearchResult aimed = SingleVariableSearch(aimed_objective, problem, start, SingleOptions{false, true});
  const std::size_t twist = static_cast<std::size_t>(body::FindDof(model, "root_twist"));
  INFO("twist: plain " << plain.pose.dof[twist] << " (" << plain.score << "), isolated " << isolated.pose.dof[twist]
                       << " (" << isolated.score << "), aimed " << aimed.pose.dof[twist] << " (" << aimed.score << ")");
  CHECK(std::abs(aimed.pose.dof[twist] - 10.0) < 1.0);  // the legs' lengths: the planted points move at second order
  CHECK(std::abs(plain.pose.dof[twist] - 10.0) > 5.0);
  CHECK(std::abs(isolated.pose.dof[twist] - 10.0) > 5.0);
  CHECK(plain.score > 10 * aimed.score);
  CHECK(isolated.score > 10 * aimed.score);
}

}  // namespace
}  // namespace ellitrack::track
