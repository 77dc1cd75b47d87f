// `ellitrack demo [--out DIR] [--motion NAME|CSV] [--scene TOML] [--scale S]
//  [--frames A:B] [--noise SIGMA] [--blur PX] [--passes N] [--smoothness A,B,..]
//  [--sweeps N] [--device NAME] [--quiet]`:
// the README's main job, on embedded data only. Renders a motion (default
// the paper's half-twisting somersault, assets/motions) of the mismatched
// target body into the paper's three cameras (assets/scenes/paper.toml) with
// sensor noise and blur (`synth`), tracks it from digitised start points with
// all 57 DoF free (`track`), and compares the result with the truth
// (`compare`): Table 1 of the paper for the variables the motion moves, the
// joint centres, seconds per frame, and where the montage videos are.
// Everything goes to DIR (default: a new folder /tmp/ellitrack-demo-XXXXXX,
// kept): DIR/synth (the sequence and its truth), DIR/track (the tracker's
// outputs), DIR/comparison.json.
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "engine/context.h"
#include "body/model_io.h"
#include "core/error.h"
#include "eval/compare.h"
#include "eval/sensitivity_summary.h"
#include "io/result_csv.h"
#include "synth/synth.h"
#include "track/run.h"
#include "track/session.h"

namespace ellitrack::app {

namespace {

namespace fs = std::filesystem;

struct DemoArgs {
  std::string out, motion = "half_twisting_somersault", scene, frames = ":", device;
  double scale = 1.0, noise = 2.0, blur = 0.5;
  int passes = -1;  // refinement passes; < 0: the session's default
  std::vector<double> smoothness;  // one refinement per value; empty: the session's default
  int sweeps = -1;                 // tracking sweeps before the refinements; < 0: the session's default
  bool quiet = false;
};

// The goals for the moved variables (benchmark figures, printed).
constexpr double kGoalRmsMm = 2.0, kGoalRmsDeg = 0.5, kGoalMaxMm = 4.0, kGoalMaxDeg = 1.2;

std::string MotionPath(const std::string& motion) {
  if (motion.find('/') != std::string::npos || fs::path(motion).extension() == ".csv") return motion;
  return AssetPath("motions/" + motion + ".csv");
}

std::string MakeOutDir(const std::string& requested) {
  if (!requested.empty()) return requested;
  std::string templ = (fs::temp_directory_path() / "ellitrack-demo-XXXXXX").string();
  if (!mkdtemp(templ.data())) throw InputError(templ, "", "cannot create a temporary folder");
  return templ;
}

// One result folder (pose.csv, joints.csv) against the truth's.
struct Result {
  eval::PoseComparison poses;
  eval::JointsComparison joints;
  eval::OrientationComparison orientations;  // the segments whose angles move
  // The limbs' rotations about their own axes (refine.split's turns), which
  // the images cannot tell from the joint below: what the split reports.
  eval::PoseComparison long_axis;
  bool met = true;  // every moved variable within the goals
};

// Mean over the variables of their RMS errors (degrees); 0 for none.
double MeanRms(const eval::PoseComparison& c) {
  double sum = 0.0;
  for (const eval::VariableError& v : c.variables) sum += v.rms_error;
  return c.variables.empty() ? 0.0 : sum / static_cast<double>(c.variables.size());
}

Result Compare(const body::BodyModel& model, const std::string& dir, const std::string& synth_dir,
               const std::vector<std::string>& moved, const std::vector<std::string>& long_axis,
               const io::PoseTable& truth) {
  Result r;
  const io::PoseTable tracked = io::ReadPoseCsv(dir + "/pose.csv");
  r.poses = eval::ComparePoses(tracked, truth, moved, dir + "/pose.csv", synth_dir + "/truth.csv");
  if (!long_axis.empty())
    r.long_axis = eval::ComparePoses(tracked, truth, long_axis, dir + "/pose.csv", synth_dir + "/truth.csv");
  const std::vector<std::string> moving = eval::VaryingSegments(model, truth);
  if (!moving.empty())  // (an empty list would compare every segment)
    r.orientations = eval::CompareOrientations(model, tracked, truth, moving, dir + "/pose.csv", synth_dir + "/truth.csv");
  r.joints = eval::CompareJointsFiles(dir + "/joints.csv", synth_dir + "/joints.csv");
  for (const eval::VariableError& v : r.poses.variables) {
    const bool mm = v.unit == eval::Unit::kMillimetre;
    r.met = r.met && v.rms_error <= (mm ? kGoalRmsMm : kGoalRmsDeg) && v.max_error <= (mm ? kGoalMaxMm : kGoalMaxDeg);
  }
  return r;
}

void Run(const DemoArgs& a) {
  if (!(a.scale > 0 && a.scale <= 4)) throw InvalidArgument("--scale: must be in (0, 4]");
  if (!(a.noise >= 0 && a.noise <= 255)) throw InvalidArgument("--noise: must be in [0, 255]");
  if (!(a.blur >= 0 && a.blur <= 100)) throw InvalidArgument("--blur: must be in [0, 100]");
  // The device first: a name that matches none fails now, not after the synthesis.
  if (a.device != "cpu") engine::VulkanContext(engine::ContextOptions{a.device});
  const std::string out = MakeOutDir(a.out);
  const bool show = !a.quiet && isatty(STDERR_FILENO);
  const std::string scene_file = a.scene.empty() ? AssetPath("scenes/paper.toml") : a.scene;
  const synth::Scene scene = synth::ScaledScene(synth::LoadScene(scene_file), a.scale);
  const body::BodyModel model = body::LoadModel(DefaultModelPath());
  const synth::Motion motion = synth::LoadMotion(MotionPath(a.motion), model);

  // 1. The synthetic sequence and its truth.
  synth::SynthOptions so;
  so.out_dir = (fs::path(out) / "synth").string();
  so.frames = a.frames;
  so.sensor = {a.blur, a.noise};
  if (!a.quiet)
    std::printf("demo: rendering %s (%s) into %zu cameras at %dx%d, noise %g, blur %g px -> %s\n",
                fs::path(motion.file).filename().c_str(), scene_file.c_str(), scene.cameras.size(),
                scene.cameras.empty() ? 0 : scene.cameras[0].width, scene.cameras.empty() ? 0 : scene.cameras[0].height,
                a.noise, a.blur, so.out_dir.c_str());
  const synth::SynthResult sr =
      synth::WriteSynthSequence(scene, model, motion, so, show ? PrintSynthProgress : std::function<void(int, int)>());

  // 2. Track it, as `ellitrack track DIR/synth/session.toml` would.
  const track::Session session = track::LoadSession(sr.session_file, DefaultModelPath());
  track::RunOptions ro;
  ro.out_dir = (fs::path(out) / "track").string();
  ro.device = a.device;
  ro.warn = PrintWarning;
  if (show) ro.progress = PrintProgress;
  if (!a.quiet) std::printf("demo: tracking %d frames, all %d DoF free -> %s\n", sr.frames, model.DofCount(), ro.out_dir.c_str());
  const track::RunSummary run = track::RunTrack(session, ro);
  for (const std::string& m : run.validation_messages) PrintWarning("Vulkan validation: " + m);

  // 3. Refine it, as `ellitrack refine DIR/synth/session.toml --out DIR/track` would.
  track::RefineRunOptions rr;
  rr.dir = ro.out_dir;
  rr.passes = a.passes;
  rr.smoothness = a.smoothness;
  rr.device = a.device;
  rr.warn = PrintWarning;
  if (show) rr.progress = PrintRefineProgress;
  rr.sweeps = a.sweeps;
  const int passes = a.passes >= 0 ? a.passes : session.refine.passes;
  const int sweeps = a.sweeps >= 0 ? a.sweeps : session.refine.sweeps;
  const std::size_t refinements = a.smoothness.empty() ? session.refine.smoothness.size() : a.smoothness.size();
  if (!a.quiet && (passes > 0 || sweeps > 0)) {
    std::printf("demo: refining (");
    if (sweeps > 0)
      std::printf("%d sweep(s), every frame tracked again, the first from the last frame to the first%s", sweeps,
                  passes > 0 ? "; then " : "");
    if (passes > 0)
      std::printf("%zu refinement(s) of %d passes, each frame searched again from its neighbours' mean%s; per "
                  "frame the lowest image score; the limbs' long-axis split; all %d time(s), each from the last one's "
                  "rows",
                  refinements, passes,
                  session.refine.cubic_starts ? " and from the cubic through two on each side" : "",
                  session.refine.repeats);
    std::printf(") -> %s/refined\n", ro.out_dir.c_str());
  }
  track::RefineSummary refined;  // none with --passes 0 --sweeps 0: the forward pass alone
  if (passes > 0 || sweeps > 0) refined = track::RunRefine(session, rr);
  for (const std::string& m : refined.validation_messages) PrintWarning("Vulkan validation: " + m);

  // 4. Compare with the truth: the forward pass and the refined result.
  const std::string truth = so.out_dir + "/truth.csv";
  const io::PoseTable truth_table = io::ReadPoseCsv(truth);
  const std::vector<std::string> moved = eval::VaryingVariables(truth_table);
  if (moved.empty()) throw InputError(truth, "", "no variable changes over the frames (pick more than one frame)");
  std::vector<std::string> long_axis;
  const std::vector<std::string> dof_names = body::DofNames(model);
  for (int d : session.refine.split.turns) long_axis.push_back(dof_names.at(static_cast<std::size_t>(d)));
  const Result forward = Compare(model, ro.out_dir, so.out_dir, moved, long_axis, truth_table);
  const std::string& refined_dir = refined.out_dir;
  const bool have_refined = refined.passes > 0 || !refined.sweep_improved.empty();
  const Result final_result =
      have_refined ? Compare(model, refined_dir, so.out_dir, moved, long_axis, truth_table) : forward;
  const double track_s = run.frames > 0 ? run.wall_s / run.frames : 0.0;
  const double refine_s = refined.frames > 0 ? refined.wall_s / refined.frames : 0.0;
  nlohmann::json j;
  j["poses"] = eval::ToJson(final_result.poses);
  j["joints"] = eval::ToJson(final_result.joints);
  if (!final_result.orientations.segments.empty()) j["orientations"] = eval::ToJson(final_result.orientations);
  const int runs = static_cast<int>(refinements) * session.refine.repeats;
  j["refine_passes"] = runs > 0 ? refined.passes / runs : 0;  // per refinement and repeat
  j["refinements"] = refinements;
  j["repeats"] = session.refine.repeats;
  j["forward"] = {{"poses", eval::ToJson(forward.poses)}, {"joints", eval::ToJson(forward.joints)}};
  if (!long_axis.empty()) {
    j["long_axis"] = eval::ToJson(final_result.long_axis);
    j["forward"]["long_axis"] = eval::ToJson(forward.long_axis);
  }
  j["seconds_per_frame"] = track_s;  // tracking alone, as before the refinement
  j["total_seconds_per_frame"] = track_s + refine_s;
  j["track_seconds_per_frame"] = track_s;
  j["refine_seconds_per_frame"] = refine_s;
  j["device"] = run.device;
  j["goals"] = {{"rms_mm", kGoalRmsMm}, {"rms_deg", kGoalRmsDeg}, {"max_mm", kGoalMaxMm}, {"max_deg", kGoalMaxDeg},
                {"met", final_result.met}};
  const std::string json_file = out + "/comparison.json";
  {
    std::ofstream json(json_file);
    json << j.dump(2) << "\n";
    json.close();
    if (!json) throw InputError(json_file, "", "cannot write file");
  }
  if (a.quiet) return;
  std::printf("\n%s%s\n%s\n", have_refined ? "refined result:\n" : "",
              eval::FormatTable(final_result.poses).c_str(), eval::FormatTable(final_result.joints).c_str());
  if (!final_result.orientations.segments.empty())
    std::printf("segments whose angles move, free of the angle sequence (rotation between tracked and true joint "
                "rotations; direction of the segment's long axis):\n%s",
                eval::FormatTable(final_result.orientations).c_str());
  if (have_refined)
    std::printf("forward pass alone: all joints RMS %.1f mm, max %.1f mm (refined: %.1f, %.1f)\n",
                forward.joints.rms_mm, forward.joints.max_mm, final_result.joints.rms_mm,
                final_result.joints.max_mm);
  if (!final_result.long_axis.variables.empty()) {
    const eval::VariableError* worst = &final_result.long_axis.variables.front();
    for (const eval::VariableError& v : final_result.long_axis.variables)
      if (v.rms_error > worst->rms_error) worst = &v;
    std::printf("limbs' rotations about their own axes (refine.split turns): mean RMS %.1f deg (forward pass %.1f), "
                "worst %s %.1f deg RMS\n",
                MeanRms(final_result.long_axis), MeanRms(forward.long_axis), worst->name.c_str(), worst->rms_error);
  }
  std::printf("time: %.2f s per frame tracking + %.2f s refining (%d frames, %s)\n", track_s, refine_s, run.frames,
              run.device.c_str());
  std::printf("goals (RMS <= %g mm / %g deg, max <= %g mm / %g deg on every moved variable): %s\n", kGoalRmsMm,
              kGoalRmsDeg, kGoalMaxMm, kGoalMaxDeg, final_result.met ? "met" : "not met");
  const std::string sensitivity = (have_refined ? refined_dir : ro.out_dir) + "/sensitivity.csv";
  if (fs::exists(sensitivity)) {
    const std::vector<eval::DofMedian> least = eval::MedianSensitivity(io::ReadFrameCsv(sensitivity));
    std::printf("least determined by the images (median score rise for +-1 deg or +-1 cm, %s):", sensitivity.c_str());
    for (std::size_t i = 0; i < least.size() && i < 8; ++i)
      std::printf("%s %s %.1f", i ? "," : "", least[i].name.c_str(), least[i].median);
    if (!least.empty()) std::printf("; most: %s %.0f", least.back().name.c_str(), least.back().median);
    std::printf("\n");
  }
  std::printf("montage videos of the forward pass (video | model | target through the mask): %s/montage_<camera>.avi\n",
              ro.out_dir.c_str());
  std::printf("figures as JSON: %s\n", json_file.c_str());
}

}  // namespace

void AddDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "Render a synthetic movement, track it with all 57 DoF free and compare with the truth (embedded data)");
  cmd->add_option("--out", args->out, "Output folder (default: a new /tmp/ellitrack-demo-XXXXXX, kept)")
      ->check(NonEmptyPath());
  cmd->add_option("--motion", args->motion,
                  "Motion: half_twisting_somersault, star_jump, piked_somersault (assets/motions) or a pose CSV");
  cmd->add_option("--scene", args->scene, "Scene file (default: assets/scenes/paper.toml)");
  cmd->add_option("--scale", args->scale, "Image size factor (focal lengths scale with it; 1 = 768x576)");
  cmd->add_option("--frames", args->frames, "Motion rows A:B (default: all)")
      ->check(NonEmpty("A:B"));
  cmd->add_option("--noise", args->noise, "Sensor noise sigma, grey levels of 255 (default 2)");
  cmd->add_option("--blur", args->blur, "Gaussian blur sigma, pixels (default 0.5)");
  cmd->add_option("--passes", args->passes, "Refinement passes (default: the session's refine.passes; 0: none)")
      ->check(CLI::Range(0, 100));
  AddNumberList(cmd, "--smoothness", args->smoothness,
                "Refinements' smoothness weights (default: the session's refine.smoothness)", 0.0, 1e9);
  cmd->add_option("--sweeps", args->sweeps, "Tracking sweeps before the refinements (default: the session's refine.sweeps)")
      ->check(CLI::Range(0, 100));
  cmd->add_option("--device", args->device, "Vulkan device name (substring), or 'cpu' for the CPU twin");
  cmd->add_flag("--quiet", args->quiet, "Only errors; the figures are in DIR/comparison.json");
  cmd->callback([args] { Run(*args); });
}

}  // namespace ellitrack::app
