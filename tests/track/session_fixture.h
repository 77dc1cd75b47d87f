// Shared fixture of the session / run / CLI tests: the synthetic sequence of
// synthetic_sequence.h written to a directory as a user would have it:
//   Calib.toml (cameras front, side, top; no distortion),
//   <camera>/%04d.png (frames), background/<camera>.png,
//   start.csv (pose CSV, one row: frame 0, the perturbed start),
//   session.toml (a reduced schedule: the 10 moved DoF free, one level-1
//   pattern round at level 1, one single-variable round at level 0, a small
//   budget, so a frame takes well under a second).
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "camera/calib_toml.h"
#include "common/temp_dir.h"
#include "io/image_file.h"
#include "io/result_csv.h"
#include "synthetic_sequence.h"

namespace ellitrack::track::testing {

inline const std::vector<std::string>& CameraNames() {
  static const std::vector<std::string> names = {"front", "side", "top"};
  return names;
}

inline camera::Camera CameraOf(const engine::View& v, const std::string& name) {
  camera::Camera c;
  c.name = name;
  c.width = v.width, c.height = v.height;
  c.fx = v.fx, c.fy = v.fy, c.cx = v.cx, c.cy = v.cy;
  c.cam_from_world = v.cam_from_world;
  return c;
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The [track] table of the tests: only the moved DoF free, one round.
// The rounds' levels as written (min_body_px = 0): at the fixture's 96 x 72
// the body is too small for any coarse level (Schedule::min_body_px) and
// every round would run at full resolution; these tests exercise the runs'
// files and passes, not that rule (tests/track/frame_tracker_test.cc does).
inline std::string ReducedScheduleToml(const body::BodyModel& model) {
  std::string text = "[track]\nmax_evaluations = 400\nmin_body_px = 0\nfixed = [";
  for (const std::string& n : body::DofNames(model))
    if (std::find(MovedDofs().begin(), MovedDofs().end(), n) == MovedDofs().end()) text += "\"" + n + "\",";
  return text + "]\n[[track.round]]\nlevel = 1\nmethod = \"pattern\"\n"
                "[[track.round]]\nlevel = 0\nmethod = \"single\"\nstep_scale = 0.25\nwhole_body = true\n";
}

// Writes everything into `dir`; `frames` frames at width x height.
// Returns the session file's path. `extra` is appended to the session text
// (before [track], so it may hold top-level keys only when it starts the file:
// use `top` for those).
struct FixtureOptions {
  int frames = 3;
  int width = 96, height = 72;
  std::string top;    // extra top-level keys
  std::string extra;  // extra tables, appended after the schedule
  std::string output;  // extra [output] keys
  // [refine] keys: by default one repeat of the refinements (their pass
  // counts are what the tests check; the repeats have their own test).
  std::string refine = "repeats = 1\n";
  bool reduced_schedule = true;  // false: no [track] table (DefaultSchedule, all 57 DoF free)
};

inline std::string WriteSessionFixture(const std::string& dir, const FixtureOptions& o = {}) {
  namespace fs = std::filesystem;
  const body::BodyModel& model = AdultModel();
  const SyntheticSequence seq = MakeSequence(o.frames, o.width, o.height);
  camera::CameraSet cams;
  for (std::size_t v = 0; v < seq.views.size(); ++v) cams.push_back(CameraOf(seq.views[v], CameraNames()[v]));
  camera::WriteCalibToml(dir + "/Calib.toml", cams);
  fs::create_directories(dir + "/background");
  std::string cameras_toml;
  for (std::size_t v = 0; v < cams.size(); ++v) {
    const std::string& name = CameraNames()[v];
    fs::create_directories(dir + "/" + name);
    for (int f = 0; f < o.frames; ++f) {
      char file[32];
      std::snprintf(file, sizeof file, "/%04d.png", f);
      io::WritePng(dir + "/" + name + file, seq.targets[static_cast<std::size_t>(f)][v]);
    }
    io::WritePng(dir + "/background/" + name + ".png", seq.backgrounds[v]);
    cameras_toml += "[[camera]]\nname = \"" + name + "\"\ninput = \"" + name + "/%04d.png\"\nbackground = \"background/" +
                    name + ".png\"\n";
  }
  {
    io::PoseCsvWriter start(dir + "/start.csv", body::DofNames(model));
    start.Write(0, 0.0, PerturbedStart(model).dof, 0.0);
  }
  // The lights of the synthetic sequence.
  std::string lights = "[lighting]\nambient = " + std::to_string(seq.lighting.ambient) + "\n";
  for (const engine::Light& l : seq.lighting.lights) {
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "[[lighting.light]]\nposition = [%.17g, %.17g, %.17g]\ndirection = [%.17g, %.17g, %.17g]\n"
                  "cone_half_angle = %.17g\npenumbra = %.17g\nintensity = %.17g\n",
                  l.position_world.x, l.position_world.y, l.position_world.z, l.direction_world.x,
                  l.direction_world.y, l.direction_world.z, l.cone_half_angle_deg, l.penumbra_deg, l.intensity);
    lights += buf;
  }
  const std::string session = dir + "/session.toml";
  WriteText(session, "calibration = \"Calib.toml\"\nmodel = \"" + std::string(ELLITRACK_DEFAULT_SOURCE_DIR) +
                         "/assets/models/adult.toml\"\n" + o.top + cameras_toml +
                         "[initial]\npose = \"start.csv\"\n[output]\nfolder = \"out\"\nmontage_scale = 1.0\n" + o.output +
                         "[refine]\n" + o.refine + lights + (o.reduced_schedule ? ReducedScheduleToml(model) : "") + o.extra);
  return session;
}

}  // namespace ellitrack::track::testing
