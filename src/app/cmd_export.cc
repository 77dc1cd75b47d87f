// `ellitrack export RESULT.csv OUT.trc|OUT.mot [--up z|y] [--rate FPS]`:
// a tracked (or true) joints.csv as an OpenSim .trc marker file, or a
// pose.csv as an OpenSim .mot storage file (io/opensim_files.h: formats,
// units, axes). The output is written whole through a temporary file: an
// error leaves an existing OUT as it was.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "core/error.h"
#include "core/folder.h"
#include "eval/compare.h"
#include "io/opensim_files.h"
#include "io/result_csv.h"
#include "io/summary_json.h"

namespace ellitrack::app {
namespace {

namespace fs = std::filesystem;

// The rows' frame numbers and times.
template <typename Row>
std::pair<std::vector<int>, std::vector<double>> FramesAndTimes(const std::vector<Row>& rows) {
  std::pair<std::vector<int>, std::vector<double>> out;
  for (const Row& r : rows) {
    out.first.push_back(r.frame);
    out.second.push_back(r.time);
  }
  return out;
}

}  // namespace

void AddExportCommand(CLI::App& app) {
  struct Args {
    std::string input, output, up = "z";
    double rate = 0.0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write joints.csv as an OpenSim .trc marker file, or pose.csv as an OpenSim .mot file");
  cmd->add_option("input", args->input, "joints.csv or pose.csv (of track, refine, render or synth)")->required();
  cmd->add_option("output", args->output, "Output file: .trc (from joints.csv) or .mot (from pose.csv)")
      ->required()
      ->check(NonEmptyPath());
  cmd->add_option("--up", args->up,
                  ".trc axes: z = the calibration's world axes as they are (default); y = OpenSim's ground "
                  "(X = world x, Y = world z, Z = -world y)")
      ->check(CLI::IsMember({"z", "y"}));
  cmd->add_option("--rate", args->rate,
                  "Frames per second written to the .trc, its Time column then the first row's time + "
                  "(frame - first frame) / FPS (default: the rate of the frame numbers and times, which are kept)")
      ->check(FiniteRange(1e-6, 1e6));
  cmd->callback([args] {
    const std::string ext = fs::path(args->output).extension().string();
    if (ext != ".trc" && ext != ".mot")
      throw InputError(args->output, "output", "must end in .trc (joint centres) or .mot (poses)");
    RequireParentFolder(args->output, "output");
    const eval::TableKind kind = eval::DetectTableKind(args->input);
    const std::string name = fs::path(args->output).filename().string();
    if (ext == ".trc") {
      if (kind != eval::TableKind::kJoints)
        throw InputError(args->input, "line 1", "a .trc is written from a joints.csv (frame,time,<joint>_x,...)");
      io::JointsTable joints = io::ReadJointsCsv(args->input);
      if (joints.rows.empty()) throw InputError(args->input, "line 2", "no rows to export");
      const auto [frames, times] = FramesAndTimes(joints.rows);
      if (args->rate > 0) io::RequireIncreasingTimes(args->input, times);  // RowRate checks them otherwise
      const double rate = args->rate > 0 ? args->rate : io::RowRate(args->input, frames, times);
      // A rate given: the Time column follows it (from the first row's time), so it cannot contradict DataRate.
      if (args->rate > 0)
        for (io::JointsRow& row : joints.rows) row.time = times.front() + (row.frame - frames.front()) / rate;
      io::WriteFileAtomically(args->output,
                              io::TrcText(joints, rate, args->up == "y" ? io::TrcAxes::kYUp : io::TrcAxes::kWorld, name));
      std::cout << "export: " << joints.rows.size() << " frames of " << joints.joint_names.size()
                << " joint centres (m) at " << rate << " fps -> " << args->output << "\n";
    } else {
      if (kind != eval::TableKind::kPose)
        throw InputError(args->input, "line 1", "a .mot is written from a pose.csv (frame,time,<DoF>...,score)");
      if (args->up != "z") throw InputError(args->output, "--up", "applies to .trc files only (a .mot holds angles)");
      if (args->rate > 0) throw InputError(args->output, "--rate", "applies to .trc files only (a .mot has times)");
      const io::PoseTable poses = io::ReadPoseCsv(args->input);
      if (poses.rows.empty()) throw InputError(args->input, "line 2", "no rows to export");
      io::RequireIncreasingTimes(args->input, FramesAndTimes(poses.rows).second);
      io::WriteFileAtomically(args->output, io::MotText(poses, "ellitrack " + fs::path(args->input).stem().string()));
      std::cout << "export: " << poses.rows.size() << " frames of " << poses.dof_names.size()
                << " DoF (m, degrees) -> " << args->output << "\n";
    }
  });
}

}  // namespace ellitrack::app
