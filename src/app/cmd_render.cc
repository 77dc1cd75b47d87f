// `ellitrack render SESSION.toml --pose POSE.csv --out DIR [--frames A:B]
//  [--device NAME]`: draws the model, segment-mask and target-through-mask
// images of every view for the poses of a pose CSV (track/run.h).
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "track/run.h"
#include "track/session.h"

namespace ellitrack::app {

namespace {

struct RenderArgs {
  std::string session, pose, out, frames, device;
};

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Draw model / segment / target-through-mask images for given poses");
  cmd->add_option("session", args->session, "Session file (TOML)")->required();
  cmd->add_option("--pose", args->pose, "Pose CSV (frame,time,DoF...,score), e.g. a run's pose.csv")->required();
  cmd->add_option("--out", args->out, "Output folder (<camera>/<frame>_{model,segment,target}.png)")
      ->check(NonEmptyPath())->required();
  cmd->add_option("--frames", args->frames, "Frame range A:B of the rows to draw (default: all)")
      ->check(NonEmpty("A:B"));
  cmd->add_option("--device", args->device, "Vulkan device name (substring), or 'cpu' for the CPU twin");
  cmd->callback([args] {
    const track::Session session = track::LoadSession(args->session, DefaultModelPath());
    const int n = track::RunRender(session, args->pose, args->out, args->frames, args->device, PrintWarning);
    std::printf("rendered %d poses into %s (their scores: %s/pose.csv)\n", n, args->out.c_str(), args->out.c_str());
  });
}

}  // namespace ellitrack::app
