// `ellitrack compare TRACKED.csv REFERENCE.csv [--vars a,b,...] [--varying] [--json]`:
// compares a tracked pose.csv with a reference pose CSV (per variable: the
// reference's range, max / RMS / mean error; millimetres for root_x/y/z,
// degrees else, angle errors modulo 360), or a joints.csv with a reference
// joints.csv (per joint: RMS / max / mean 3-D distance, mm), rows matched by
// frame number. Prints a table like the paper's Table 1, or --json the same
// figures (eval/compare.h). docs/compare.md.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/commands.h"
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
  cmd->callback([args] {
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
