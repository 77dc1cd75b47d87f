#include "synth/target_body.h"

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>

#include "body/kinematics.h"
#include "synth/target_render.h"
#include "synth_test_util.h"

namespace ellitrack::synth {
namespace {

TEST_CASE("the target body keeps the skeleton and the solids' volumes, with capsule shapes") {
  const body::BodyModel& model = testing::Adult();
  const TargetBody unperturbed = MakeTargetBody(model, {.perturbation = 0.0});
  REQUIRE(static_cast<int>(unperturbed.solids.size()) == model.SolidCount());
  const std::vector<int> offsets = body::SolidOffsets(model);
  int capsules = 0;
  for (int s = 0; s < model.SegmentCount(); ++s)
    for (int i = offsets[static_cast<std::size_t>(s)]; i < offsets[static_cast<std::size_t>(s) + 1]; ++i) {
      const TargetSolid& t = unperturbed.solids[static_cast<std::size_t>(i)];
      const body::Solid& solid = model.segments[static_cast<std::size_t>(s)].solids[static_cast<std::size_t>(i - offsets[static_cast<std::size_t>(s)])];
      CHECK(t.segment == s);
      CHECK(t.colour == solid.colour);
      CHECK(TargetSolidVolume(t) == Approx(body::SolidVolume(solid)).epsilon(1e-9));
      CHECK(glm::determinant(t.segment_from_local) == Approx(1.0));
      capsules += t.half_length > 0 ? 1 : 0;
    }
  CHECK(capsules > model.SolidCount() / 2);  // limbs and trunk become capsules

  // Perturbed: a few per cent on each scale, deterministic from the seed.
  const TargetBody a = MakeTargetBody(model, {.seed = 7}), b = MakeTargetBody(model, {.seed = 7}),
                   c = MakeTargetBody(model, {.seed = 8});
  for (std::size_t i = 0; i < a.solids.size(); ++i) {
    CHECK(a.solids[i].scale == b.solids[i].scale);
    for (int k = 0; k < 3; ++k) {
      const double r = a.solids[i].scale[k] / unperturbed.solids[i].scale[k];
      CHECK(r >= 0.97 - 1e-12);
      CHECK(r <= 1.03 + 1e-12);
    }
  }
  CHECK(a.solids[0].scale != c.solids[0].scale);
  CHECK_THROWS(MakeTargetBody(model, {.perturbation = 0.7}));
}

TEST_CASE("no capsules and no perturbation give the model's ellipsoids") {
  const body::BodyModel& model = testing::Adult();
  const body::Pose pose = testing::TestPose(3);
  const std::vector<Capsule> caps = PoseCapsules(model, MakeTargetBody(model, {.capsule_fraction = 0, .perturbation = 0}), pose);
  const std::vector<Ellipsoid> ells = body::PoseEllipsoids(model, pose);
  REQUIRE(caps.size() == ells.size());
  for (std::size_t i = 0; i < caps.size(); ++i) {
    CHECK(caps[i].half_length == 0);
    CHECK(caps[i].segment == ells[i].segment);
    // Same quadric: linear^T linear and the centre agree (axes may be permuted).
    const glm::dmat3 qa = glm::transpose(caps[i].linear) * caps[i].linear, qb = glm::transpose(ells[i].linear) * ells[i].linear;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) CHECK(qa[r][k] == Approx(qb[r][k]).epsilon(1e-9).margin(1e-9));
    const glm::dvec3 ca = -(glm::inverse(caps[i].linear) * caps[i].offset), cb = -(glm::inverse(ells[i].linear) * ells[i].offset);
    CHECK(glm::length(ca - cb) < 1e-12);
  }
}

TEST_CASE("target silhouettes differ from the model's by a few per cent yet overlap > 90 %") {
  const body::BodyModel& model = testing::Adult();
  const Scene scene = testing::PaperScene(0.5);  // 384 x 288
  const std::vector<engine::View> views = SceneViews(scene);
  const body::Pose pose = testing::TestPose(2);
  const auto model_caps = PoseCapsules(model, MakeTargetBody(model, {.capsule_fraction = 0, .perturbation = 0}), pose);
  const auto target_caps = PoseCapsules(model, MakeTargetBody(model), pose);
  for (std::size_t v = 0; v < views.size(); ++v) {
    cv::Mat ma, mb;
    RenderTarget(model_caps, views[v], scene.lighting, cv::Mat(), &ma);
    RenderTarget(target_caps, views[v], scene.lighting, cv::Mat(), &mb);
    const cv::Mat a = ma != 255, b = mb != 255;
    const double both = cv::countNonZero(a & b), either = cv::countNonZero(a | b);
    const double differ = either - both;
    INFO("view " << v << ": union " << either << " px, differing " << differ);
    CHECK(either > 500);
    CHECK(both / either > 0.9);       // overlap (intersection over union)
    CHECK(differ / either > 0.02);    // yet not the same body
  }
}

}  // namespace
}  // namespace ellitrack::synth
