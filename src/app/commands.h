// Each `ellitrack <command>` lives in its own cmd_<command>.cc and registers
// itself on the CLI11 app. A command's callback throws ellitrack::Error on bad
// input; main() turns that into one line on stderr and exit code 1.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace ellitrack::track {
struct Progress;
struct RefineProgress;
}

namespace ellitrack::app {

void AddBenchCommand(CLI::App& app);
void AddModelCommand(CLI::App& app);
void AddTrackCommand(CLI::App& app);
void AddRefineCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddCompareCommand(CLI::App& app);
void AddSynthCommand(CLI::App& app);
void AddDemoCommand(CLI::App& app);
void AddExportCommand(CLI::App& app);

// The installed assets folder: $ELLITRACK_ASSET_DIR, else the build's
// (the source tree's assets/); AssetPath("models/adult.toml") etc.
std::string AssetPath(const std::string& relative);
// The installed default body model: $ELLITRACK_ASSET_DIR (else the build's
// assets folder) + "/models/adult.toml".
std::string DefaultModelPath();
// Thrown by a command to make main() return `code` without a message
// (the command has said why).
struct ExitCode {
  int code = 0;
};

// CLI11 validator: a finite number in [lo, hi] (CLI::Range lets nan through).
CLI::Validator FiniteRange(double lo, double hi);
// CLI11 validator: a non-empty path (`--out ""`, e.g. from an unset shell
// variable, would otherwise mean "the default folder" and overwrite it).
CLI::Validator NonEmptyPath();
// The same for any text option (`--frames ""` would otherwise mean "all").
CLI::Validator NonEmpty(const std::string& type_name);

// A comma-separated list of numbers in [lo, hi] (e.g. --smoothness
// 0,0.03,1) into `target`, which must outlive parsing; integers only for
// std::vector<int>. Parsed here rather than by CLI11's delimiter, which
// drops empty items ("1,,2" would pass as 1,2, and "," would take the next
// argument): an empty item is refused with the option's name.
CLI::Option* AddNumberList(CLI::App* cmd, const std::string& name, std::vector<double>& target,
                           const std::string& description, double lo, double hi);
CLI::Option* AddNumberList(CLI::App* cmd, const std::string& name, std::vector<int>& target,
                           const std::string& description, int lo, int hi);

// A one-line progress bar on stderr (frames done, fields/s, ETA).
void PrintProgress(const track::Progress& p);
void PrintRefineProgress(const track::RefineProgress& p);
// "synth: done/total frames" on stderr, one line rewritten.
void PrintSynthProgress(int done, int total);

// "ellitrack: warning: <line>" on stderr.
void PrintWarning(const std::string& line);

}  // namespace ellitrack::app
