// `ellitrack synth`: renders a motion of the mismatched target body
// (synth/target_body.h) into the cameras of a scene (synth/scene.h) and
// writes a sequence that `ellitrack track DIR/session.toml` tracks as is,
// with its truth:
//
//   DIR/<camera>/%04d.png        frames 0..N-1 (motion rows A..B-1 of --frames)
//   DIR/background/<camera>.png  the empty scene, with its own sensor noise
//   DIR/truth.csv                the true pose per frame (io::PoseCsvWriter; score 0)
//   DIR/joints.csv               the true joint centres (body::JointCentres; world, metres)
//   DIR/Calib.toml               the cameras (camera::WriteCalibToml; zero distortion)
//   DIR/digitised/<camera>.csv   frame 0's joint centres projected into each
//                                camera (`name,u,v`, pixels, centre of the top-left
//                                pixel at (0, 0)) plus Gaussian noise; points
//                                outside the image are left out
//   DIR/model.toml               the tracking model (the ellipsoid model given)
//   DIR/session.toml             calibration, model, fps, the cameras' inputs,
//                                backgrounds and digitised points, the scene's
//                                lighting, score.background = true, output.folder = "track"
//
// Frame numbers in every output are 0..N-1 and time = frame / fps, fps being
// the motion's rate: the same numbering and times as the tracker's pose.csv.
// Every frame's images are seeded from (seed, motion row, camera): a frame
// does not depend on the others, and --frames picks identical images.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "body/model.h"
#include "synth/motion.h"
#include "synth/scene.h"
#include "synth/sensor.h"
#include "synth/target_body.h"

namespace ellitrack::synth {

struct SynthOptions {
  std::string out_dir;             // DIR, created if absent
  std::string frames = ":";        // motion rows A:B (io::ParseFrameRange over the rows)
  SensorOptions sensor{0.5, 2.0};  // blur 0.5 px, noise 2 grey levels
  double digitise_noise_px = 1.0;  // sigma of the noise on the digitised points, pixels (>= 0)
  std::uint32_t seed = 1;          // images and digitised points; also the target body's unless set there
  TargetOptions body;              // body.seed is used as given
};

struct SynthResult {
  int frames = 0;
  double fps = 25.0;
  std::string session_file;  // DIR/session.toml
};

// progress(done, total) after every frame written. Throws InputError /
// InvalidArgument for bad options (names the option) or unwritable files.
SynthResult WriteSynthSequence(const Scene& scene, const body::BodyModel& model, const Motion& motion,
                               const SynthOptions& options,
                               const std::function<void(int, int)>& progress = nullptr);

}  // namespace ellitrack::synth
