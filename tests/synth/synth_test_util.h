// Shared helpers of the synth tests: the adult model, the paper scene (small),
// and a short motion written as a pose CSV.
#pragma once

#include <string>

#include <catch2/catch.hpp>

#include "body/model.h"
#include "body/model_io.h"
#include "io/result_csv.h"
#include "synth/scene.h"

namespace ellitrack::synth::testing {

inline std::string SourceDir() { return ELLITRACK_DEFAULT_SOURCE_DIR; }

inline const body::BodyModel& Adult() {
  static const body::BodyModel model = body::LoadModel(SourceDir() + "/assets/models/adult.toml");
  return model;
}

inline std::string PaperScenePath() { return SourceDir() + "/assets/scenes/paper.toml"; }

// assets/scenes/paper.toml scaled (0.125: 96 x 72).
inline Scene PaperScene(double scale) { return ScaledScene(LoadScene(PaperScenePath()), scale); }

inline void SetDof(body::Pose& pose, const char* name, double value) {
  const int d = body::FindDof(Adult(), name);
  REQUIRE(d >= 0);
  pose.dof[static_cast<std::size_t>(d)] = value;
}

// Frame f of a small test motion: the start of a forward somersault with a
// little twist, arms rising sideways (metres, degrees).
inline body::Pose TestPose(int f) {
  body::Pose p = body::ZeroPose(Adult());
  SetDof(p, "root_x", 0.02 * f);
  SetDof(p, "root_z", 1.0 + 0.015 * f);
  SetDof(p, "root_somersault", 3.0 * f);
  SetDof(p, "root_twist", 2.0 * f);
  SetDof(p, "l_shoulder_abduction", 30.0 + 5.0 * f);
  SetDof(p, "r_shoulder_abduction", 25.0 + 5.0 * f);
  SetDof(p, "l_hip_flexion", 10.0 + 2.0 * f);
  SetDof(p, "r_knee_flexion", 15.0);
  return p;
}

// `frames` rows of TestPose at `fps`.
inline void WriteTestMotion(const std::string& path, int frames, double fps = 50.0) {
  io::PoseCsvWriter w(path, body::DofNames(Adult()));
  for (int f = 0; f < frames; ++f) w.Write(f, f / fps, TestPose(f).dof, 0.0);
}

}  // namespace ellitrack::synth::testing
