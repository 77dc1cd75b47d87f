// `ellitrack track SESSION.toml [--out DIR] [--frames A:B] [--resume]
//  [--device NAME] [--quiet]`: tracks the session's frames, writing pose.csv,
// joints.csv, summary.json, PNGs and montage videos frame by frame
// (track/run.h). Progress (frames done, fields/s, ETA) goes to stderr when it
// is a terminal; --quiet silences it and the closing line. SIGINT / SIGTERM
// stop after the current frame with the outputs closed (exit code 130).
// `ellitrack refine SESSION.toml [--out DIR] [--passes N] [--smoothness A,B,..]
//  [--sweeps N] [--repeats N] [--device NAME] [--resume] [--quiet]`: the temporal refinement of a track's results into
// DIR/refined/ (track/run.h RunRefine); after a stop, --resume continues
// from the journal.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <charconv>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "track/run.h"
#include "track/session.h"
#include "track/toml_fields.h"

namespace ellitrack::app {

CLI::Validator FiniteRange(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) {
        double v = 0;
        try {
          std::size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return "'" + text + "' is not a number";
        } catch (const std::exception&) {
          return "'" + text + "' is not a number";
        }
        if (!(v >= lo && v <= hi))  // false for nan
          return "value " + text + " is not a finite number in " + track::ShortestDouble(lo) + " .. " +
                 track::ShortestDouble(hi);
        return std::string();
      },
      "FLOAT in [" + track::ShortestDouble(lo) + ", " + track::ShortestDouble(hi) + "]");
}

namespace {
// The items of `text` split at commas, each checked by `parse` (which
// returns an error text, empty when the item is good).
template <typename T>
std::vector<T> ParseList(const std::string& name, const std::string& text,
                         const std::function<std::string(const std::string&, T&)>& parse) {
  std::vector<T> out;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = text.find(',', begin);
    const std::string item = text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    if (item.empty())
      throw CLI::ValidationError(name, "'" + text + "' has an empty item (expected comma-separated numbers, e.g. 0,0.1)");
    T v{};
    const std::string error = parse(item, v);
    if (!error.empty()) throw CLI::ValidationError(name, error);
    out.push_back(v);
    if (comma == std::string::npos) return out;
    begin = comma + 1;
  }
}
}  // namespace

CLI::Option* AddNumberList(CLI::App* cmd, const std::string& name, std::vector<double>& target,
                           const std::string& description, double lo, double hi) {
  const CLI::Validator range = FiniteRange(lo, hi);
  return cmd
      ->add_option_function<std::string>(
          name,
          [name, &target, range](const std::string& text) {
            target = ParseList<double>(name, text, [&range](const std::string& item, double& v) {
              std::string copy = item;
              const std::string error = range(copy);
              if (error.empty()) v = std::stod(item);
              return error;
            });
          },
          description + " (comma-separated)")
      ->type_name("LIST");
}

CLI::Option* AddNumberList(CLI::App* cmd, const std::string& name, std::vector<int>& target,
                           const std::string& description, int lo, int hi) {
  return cmd
      ->add_option_function<std::string>(
          name,
          [name, &target, lo, hi](const std::string& text) {
            target = ParseList<int>(name, text, [lo, hi](const std::string& item, int& v) {
              const auto [ptr, err] = std::from_chars(item.data(), item.data() + item.size(), v);
              if (err != std::errc() || ptr != item.data() + item.size()) return "'" + item + "' is not a whole number";
              if (v < lo || v > hi)
                return "value " + item + " is not in " + std::to_string(lo) + " .. " + std::to_string(hi);
              return std::string();
            });
          },
          description + " (comma-separated)")
      ->type_name("LIST");
}

CLI::Validator NonEmpty(const std::string& type_name) {
  return CLI::Validator(
      [](std::string& text) { return text.empty() ? std::string("must not be empty") : std::string(); }, type_name);
}

CLI::Validator NonEmptyPath() { return NonEmpty("PATH"); }

std::string AssetPath(const std::string& relative) {
  const char* dir = std::getenv("ELLITRACK_ASSET_DIR");
  return std::string(dir && *dir ? dir : ELLITRACK_ASSET_DIR) + "/" + relative;
}

std::string DefaultModelPath() { return AssetPath("models/adult.toml"); }

void PrintWarning(const std::string& line) { std::fprintf(stderr, "ellitrack: warning: %s\n", line.c_str()); }

void PrintSynthProgress(int done, int total) {
  std::fprintf(stderr, "\rsynth: %d/%d frames ", done, total);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void PrintProgress(const track::Progress& p) {
  const double rate = p.elapsed_s > 0 ? p.done / p.elapsed_s : 0.0;
  const int eta = rate > 0 ? static_cast<int>((p.total - p.done) / rate + 0.5) : 0;
  const int width = 30, filled = p.total > 0 ? width * p.done / p.total : width;
  std::fprintf(stderr, "\r[%s%s] %d/%d frames, %.2f fields/s, ETA %d:%02d ", std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), p.done, p.total, rate, eta / 60, eta % 60);
  if (p.done == p.total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void PrintRefineProgress(const track::RefineProgress& p) {
  std::fprintf(stderr, "\rrefine: pass %d/%d, %d/%d frames, %.0f s ", p.pass, p.passes, p.done, p.total, p.elapsed_s);
  if (p.pass == p.passes && p.done == p.total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

namespace {

struct TrackArgs {
  std::string session;
  track::RunOptions run;
  bool quiet = false;
};

// Set by SIGINT / SIGTERM: the run stops after the current frame. The
// handler is one-shot (SA_RESETHAND), so a second Ctrl-C kills at once.
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void OnStopSignal(int) { g_stop.store(true); }

void InstallStopHandler() {
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sa.sa_flags = SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// A run's hooks: warnings to stderr, `progress` on a terminal unless quiet,
// a clean stop on SIGINT / SIGTERM.
template <typename Options, typename ProgressFn>
void AttachHooks(Options& run, bool quiet, ProgressFn progress) {
  run.warn = PrintWarning;
  if (!quiet && isatty(STDERR_FILENO)) run.progress = progress;
  run.stop = &g_stop;
  InstallStopHandler();
}

void PrintValidation(const std::vector<std::string>& messages) {
  for (const std::string& m : messages) PrintWarning("Vulkan validation: " + m);
}

void RunTrackCommand(const TrackArgs& a) {
  const track::Session session = track::LoadSession(a.session, DefaultModelPath());
  track::RunOptions run = a.run;
  AttachHooks(run, a.quiet, PrintProgress);
  const track::RunSummary s = track::RunTrack(session, run);
  PrintValidation(s.validation_messages);
  const std::string out = run.out_dir.empty() ? session.output.folder : run.out_dir;
  if (s.interrupted) {
    std::fprintf(stderr, "\nellitrack: interrupted after %d frames (last %d); continue with --resume\n", s.frames,
                 s.first_frame + s.frames - 1);
    throw ExitCode{130};
  }
  if (a.quiet) return;
  if (s.frames == 0)
    std::printf("nothing to track: %s already holds every frame of the range\n", out.c_str());
  else
    std::printf("tracked %d frames from %d in %.1f s (%.2f s/frame) on %s; outputs in %s\n", s.frames, s.first_frame,
                s.wall_s, s.wall_s / s.frames, s.device.c_str(), out.c_str());
}

struct RefineArgs {
  std::string session;
  track::RefineRunOptions run;
  bool quiet = false;
};

void RunRefineCommand(const RefineArgs& a) {
  const track::Session session = track::LoadSession(a.session, DefaultModelPath());
  track::RefineRunOptions run = a.run;
  AttachHooks(run, a.quiet, PrintRefineProgress);
  const track::RefineSummary s = track::RunRefine(session, run);
  PrintValidation(s.validation_messages);
  const std::string& dir = s.out_dir;
  if (s.interrupted) {
    std::fprintf(stderr, "\nellitrack: interrupted; %s holds %d complete passes; continue with --resume\n", dir.c_str(),
                 s.passes);
    throw ExitCode{130};
  }
  if (a.quiet) return;
  std::printf("refined %d frames in %d passes (estimates changed:", s.frames, s.passes);
  for (int n : s.improved) std::printf(" %d", n);
  std::printf(") in %.1f s on %s", s.wall_s, s.device.c_str());
  if (s.resumed > 0) std::printf(", %d frame visits taken from the journal", s.resumed);
  std::printf("; outputs in %s\n", dir.c_str());
}

}  // namespace

void AddRefineCommand(CLI::App& app) {
  auto args = std::make_shared<RefineArgs>();
  CLI::App* cmd = app.add_subcommand(
      "refine", "Search every tracked frame again from its neighbours' mean, keep what scores better (DIR/refined/)");
  cmd->add_option("session", args->session, "Session file (TOML), see docs/session.md")->required();
  cmd->add_option("--out", args->run.dir, "The track's output folder (default: the session's output.folder)")
      ->check(NonEmptyPath());
  cmd->add_option("--passes", args->run.passes, "Passes over the sequence (default: the session's refine.passes)")
      ->check(CLI::Range(0, 100));
  AddNumberList(cmd, "--smoothness", args->run.smoothness,
                "Refinements' smoothness weights (default: the session's refine.smoothness)", 0.0, 1e9);
  cmd->add_option("--sweeps", args->run.sweeps,
                  "Tracking sweeps before the refinements, the first backward (default: the session's refine.sweeps)")
      ->check(CLI::Range(0, 100));
  cmd->add_option("--repeats", args->run.repeats,
                  "Times the refinements run, each from the last one's split rows (default: the session's "
                  "refine.repeats)")
      ->check(CLI::Range(1, 100));
  cmd->add_option("--device", args->run.device, "Vulkan device name (substring), or 'cpu' for the CPU twin");
  cmd->add_flag("--resume", args->run.resume, "Continue an interrupted refinement (DIR/refined/journal.jsonl)");
  cmd->add_flag("--quiet", args->quiet, "No progress, no closing line");
  cmd->callback([args] { RunRefineCommand(*args); });
}

void AddTrackCommand(CLI::App& app) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* cmd = app.add_subcommand("track", "Track a session's frames (pose.csv, joints.csv, summary.json, images)");
  cmd->add_option("session", args->session, "Session file (TOML), see docs/session.md")->required();
  cmd->add_option("--out", args->run.out_dir, "Output folder (default: the session's output.folder)")
      ->check(NonEmptyPath());
  cmd->add_option("--frames", args->run.frames, "Frame range A:B (frames A..B-1; default: the session's)")
      ->check(NonEmpty("A:B"));
  cmd->add_flag("--resume", args->run.resume, "Continue after the last frame pose.csv and joints.csv both hold");
  cmd->add_option("--device", args->run.device, "Vulkan device name (substring), or 'cpu' for the CPU twin");
  cmd->add_flag("--quiet", args->quiet, "No progress bar, no closing line");
  cmd->callback([args] { RunTrackCommand(*args); });
}

}  // namespace ellitrack::app
