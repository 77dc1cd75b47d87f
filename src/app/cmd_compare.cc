// `ellitrack compare TRACKED.csv REFERENCE.csv [--vars a,b,...] [--varying] [--json]`:
// compares a tracked pose.csv with a reference pose CSV (per variable: the
// reference's range, max / RMS / mean error; millimetres for root_x/y/z,
// degrees else, angle errors modulo 360), or a joints.csv with a reference
// joints.csv (per joint: RMS / max / mean 3-D distance, mm), rows matched by
// frame number. Prints a table like the paper's Table 1, or --json the same
// figures (eval/compare.h). With --orientations, pose tables are compared
// per segment instead, free of the angle sequence: the angle of the rotation
// between tracked and true joint rotations and between the segments' long
// axes (degrees; --model names the model whose joints define the angles,
// default assets/models/adult.toml). docs/compare.md.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "body/model_io.h"
#include "core/error.h"
#include "eval/compare.h"
#include "io/result_csv.h"

namespace ellitrack::app {

void AddCompareCommand(CLI::App& app) {
  struct Args {
    std::string tracked, reference;
    std::vector<std::string> vars;
    bool varying = false;
    bool json = false;
    bool orientations = false;
    std::string model;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("compare", "Compare tracked poses or joint centres with the truth (Table 1)");
  cmd->add_option("tracked", args->tracked, "Tracked pose.csv or joints.csv")->required();
  cmd->add_option("reference", args->reference, "Reference (true) pose CSV or joints.csv")->required();
  cmd->add_option("--vars", args->vars, "Variables (DoF names, or joint names for joints.csv), comma-separated "
                                        "(default: every one both files have)")
      ->delimiter(',');
  CLI::Option* varying =
      cmd->add_flag("--varying", args->varying, "Only the variables that change in the reference (pose tables)");
  varying->excludes(cmd->get_option("--vars"));
  cmd->add_flag("--json", args->json, "Print the figures as JSON");
  cmd->add_flag("--orientations", args->orientations,
                "Pose tables: per segment, the rotation and long-axis direction errors, free of the angle "
                "sequence (--vars then names segments or joints)");
  cmd->add_option("--model", args->model, "Model whose joints define the angles (default: assets/models/adult.toml)")
      ->needs(cmd->get_option("--orientations"));
  cmd->callback([args] {
    if (args->orientations) {
      for (const std::string& f : {args->tracked, args->reference})
        if (eval::DetectTableKind(f) != eval::TableKind::kPose)
          throw InputError(f, "line 1", "--orientations compares pose tables, not joints.csv");
      const std::string model_file = args->model.empty() ? DefaultModelPath() : args->model;
      const body::BodyModel model = body::LoadModel(model_file);
      const io::PoseTable tracked = io::ReadPoseCsv(args->tracked), reference = io::ReadPoseCsv(args->reference);
      std::vector<std::string> segments = args->vars;
      if (args->varying) {
        segments = eval::VaryingSegments(model, reference);
        if (segments.empty()) throw InputError(args->reference, "--varying", "no segment's angles change over the frames");
      }
      const eval::OrientationComparison c =
          eval::CompareOrientations(model, tracked, reference, segments, args->tracked, args->reference, model_file);
      std::cout << (args->json ? ToJson(c).dump(2) + "\n" : FormatTable(c));
      return;
    }
    if (eval::DetectTableKind(args->reference) == eval::TableKind::kJoints) {
      if (args->varying) throw InputError(args->reference, "--varying", "applies to pose tables, not joints.csv");
      const eval::JointsComparison c = eval::CompareJointsFiles(args->tracked, args->reference, args->vars);
      std::cout << (args->json ? ToJson(c).dump(2) + "\n" : FormatTable(c));
      return;
    }
    std::vector<std::string> vars = args->vars;
    if (args->varying) {
      vars = eval::VaryingVariables(io::ReadPoseCsv(args->reference));
      if (vars.empty()) throw InputError(args->reference, "--varying", "no variable changes over the frames");
    }
    const eval::PoseComparison c = eval::ComparePoseFiles(args->tracked, args->reference, vars);
    std::cout << (args->json ? ToJson(c).dump(2) + "\n" : FormatTable(c));
  });
}

}  // namespace ellitrack::app
