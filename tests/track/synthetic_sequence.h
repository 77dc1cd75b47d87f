// Shared fixture of the track tests: the adult template model, three views
// as in the paper (front, side, top), and a short synthetic motion whose
// targets are rendered by the engine from a *differently shaped* body (every
// solid scaled by `shape_scale`), over noisy backgrounds, plus pixel noise,
// so that tracking is not trivially exact.
#pragma once

#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <opencv2/core.hpp>

#include "body/kinematics.h"
#include "body/model.h"
#include "body/model_io.h"
#include "engine/context.h"
#include "engine/cpu_engine.h"
#include "engine/frame_images.h"
#include "engine/synthetic_scene.h"
#include "track/frame_tracker.h"

namespace ellitrack::track::testing {

inline engine::VulkanContext& TestContext() {
  static engine::VulkanContext context;
  return context;
}

inline void RequireNoValidationMessages() {
  const auto messages = TestContext().TakeValidationMessages();
  for (const auto& m : messages) UNSCOPED_INFO("validation: " << m);
  REQUIRE(messages.empty());
}

inline const body::BodyModel& AdultModel() {
  static const body::BodyModel model =
      body::LoadModel(std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml");
  return model;
}

inline void Set(const body::BodyModel& model, body::Pose& pose, const char* name, double value) {
  const int d = body::FindDof(model, name);
  REQUIRE(d >= 0);
  pose.dof[static_cast<std::size_t>(d)] = value;
}

// The variables the motion moves (the paper's 10: pelvis position and
// orientation, arm abductions, thigh elevations).
inline const std::vector<std::string>& MovedDofs() {
  static const std::vector<std::string> names = {
      "root_x", "root_y", "root_z", "root_somersault", "root_tilt", "root_twist",
      "l_shoulder_abduction", "r_shoulder_abduction", "l_hip_flexion", "r_hip_flexion"};
  return names;
}

// Truth of frame f: a step forward with a little somersault and twist,
// arms rising sideways, thighs rising (metres, degrees).
inline body::Pose TruePose(const body::BodyModel& model, int f) {
  body::Pose p = body::ZeroPose(model);
  const std::vector<double> base = {0.0, 0.0, 0.95, 4.0, 2.0, 6.0, 40.0, 35.0, 20.0, 12.0};
  const std::vector<double> rate = {0.04, 0.01, 0.01, 3.0, 1.0, 4.0, 8.0, 10.0, 6.0, 5.0};
  for (std::size_t i = 0; i < base.size(); ++i) Set(model, p, MovedDofs()[i].c_str(), base[i] + rate[i] * f);
  return p;
}

// The start of frame 0: the truth perturbed by a few cm and degrees.
inline body::Pose PerturbedStart(const body::BodyModel& model) {
  body::Pose p = TruePose(model, 0);
  const std::vector<double> delta = {0.03, -0.02, 0.02, 4.0, -3.0, -5.0, 6.0, -6.0, 5.0, -5.0};
  for (std::size_t i = 0; i < delta.size(); ++i) {
    const int d = body::FindDof(model, MovedDofs()[i]);
    p.dof[static_cast<std::size_t>(d)] += delta[i];
  }
  return p;
}

inline cv::Mat ToMat(const std::vector<std::uint8_t>& rgb, int width, int height) {
  return cv::Mat(height, width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data())).clone();
}

struct SyntheticSequence {
  std::vector<engine::View> views;
  engine::Lighting lighting;
  std::vector<body::Pose> truth;                // per frame
  std::vector<std::vector<cv::Mat>> targets;    // [frame][view], RGB8
  std::vector<cv::Mat> backgrounds;             // [view], RGB8
  bool with_backgrounds = true;

  std::shared_ptr<const engine::FrameImages> Images(int frame) const {
    return std::make_shared<engine::FrameImages>(views, targets.at(static_cast<std::size_t>(frame)),
                                                 with_backgrounds ? std::span<const cv::Mat>(backgrounds)
                                                                  : std::span<const cv::Mat>());
  }
};

// Front (+x), side (-y, the lit side) and top views of the subject centred
// at z = 0.9 m; `frames` frames of TruePose rendered from a body whose
// solids are scaled by `shape_scale`. Without backgrounds the targets show
// the body over black.
// `adjust`, when given, changes each frame's TruePose before it is rendered
// (and is the truth).
inline SyntheticSequence MakeSequence(int frames, int width = 160, int height = 120, bool with_backgrounds = true,
                                      double shape_scale = 1.03, std::uint32_t seed = 5,
                                      const std::function<void(body::Pose&)>& adjust = {}) {
  const body::BodyModel& model = AdultModel();
  body::BodyModel shaped = model;
  for (auto& seg : shaped.segments)
    for (auto& solid : seg.solids) solid.semi_axes *= shape_scale;
  std::mt19937 rng(seed);
  SyntheticSequence s;
  s.with_backgrounds = with_backgrounds;
  const glm::dvec3 centre(0.0, 0.0, 0.9);
  s.views = {engine::synthetic::LookAtView({5.0, 0.0, 1.0}, centre, width, height, 32.0),
             engine::synthetic::LookAtView({0.0, -5.0, 1.0}, centre, width, height, 32.0),
             engine::synthetic::LookAtView({0.0, 0.0, 5.5}, centre, width, height, 34.0)};
  s.lighting = engine::synthetic::TwoSpotLights(centre);
  for (int v = 0; v < 3; ++v) {
    cv::Mat bg = with_backgrounds ? ToMat(engine::synthetic::NoiseImage(rng, width, height, 10, 90), width, height)
                                  : cv::Mat(height, width, CV_8UC3, cv::Scalar(0, 0, 0));
    s.backgrounds.push_back(bg);
  }
  engine::CpuEngine cpu;
  cpu.SetScene(s.views, s.lighting);
  cpu.SetImages(std::make_shared<engine::FrameImages>(s.views, s.backgrounds, s.backgrounds));
  std::normal_distribution<double> noise(0.0, 2.0);
  for (int f = 0; f < frames; ++f) {
    s.truth.push_back(TruePose(model, f));
    if (adjust) adjust(s.truth.back());
    const auto renders = cpu.RenderViews(body::PoseEllipsoids(shaped, s.truth.back()), ~std::uint64_t{0}, 0);
    std::vector<cv::Mat> targets;
    for (const auto& r : renders) {
      cv::Mat t = ToMat(r.model_rgb, width, height);
      for (auto it = t.begin<cv::Vec3b>(); it != t.end<cv::Vec3b>(); ++it)
        for (int c = 0; c < 3; ++c) (*it)[c] = cv::saturate_cast<std::uint8_t>((*it)[c] + noise(rng));
      targets.push_back(t);
    }
    s.targets.push_back(std::move(targets));
  }
  return s;
}

// One frame of MakeSequence(1, width, height) on the CPU twin, its images
// set, scored with the background term (`options`).
struct OneFrame {
  SyntheticSequence seq;
  engine::CpuEngine cpu;
  TrackOptions options;
  explicit OneFrame(int width = 160, int height = 120, const std::function<void(body::Pose&)>& adjust = {})
      : seq(MakeSequence(1, width, height, true, 1.03, 5, adjust)) {
    cpu.SetScene(seq.views, seq.lighting);
    cpu.SetImages(seq.Images(0));
    options.score.weights.background = true;
  }
};

}  // namespace ellitrack::track::testing
