// `ellitrack synth SCENE.toml --motion MOTION.csv --out DIR [--noise SIGMA]
//  [--blur PX] [--seed N] [--frames A:B] [--model MODEL.toml] [--scale S]
//  [--digitise-noise PX] [--capsule F] [--perturb F] [--quiet]`:
// renders a motion of the mismatched target body into the scene's cameras
// and writes the sequence, its truth and a session file (synth/synth.h,
// docs/synth.md). Progress goes to stderr on a terminal.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "body/model_io.h"
#include "core/error.h"
#include "synth/synth.h"

namespace ellitrack::app {

namespace {

struct SynthArgs {
  std::string scene, motion, out, frames = ":", model;
  double noise = 2.0, blur = 0.5, scale = 1.0, digitise_noise = 1.0, capsule = 0.5, perturb = 0.03;
  std::uint32_t seed = 1;
  bool quiet = false;
};

void CheckRange(const char* option, double v, double lo, double hi, bool lo_open = false) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s: must be in %s%g, %g], not %g", option, lo_open ? "(" : "[", lo, hi, v);
    throw InvalidArgument(buf);
  }
}

void Run(const SynthArgs& a) {
  CheckRange("--noise", a.noise, 0, 255);
  CheckRange("--blur", a.blur, 0, 100);
  CheckRange("--scale", a.scale, 0, 16, true);
  CheckRange("--digitise-noise", a.digitise_noise, 0, 1000);
  CheckRange("--capsule", a.capsule, 0, 10);
  CheckRange("--perturb", a.perturb, 0, 0.49);
  const synth::Scene scene = synth::ScaledScene(synth::LoadScene(a.scene), a.scale);
  const body::BodyModel model = body::LoadModel(a.model.empty() ? DefaultModelPath() : a.model);
  const synth::Motion motion = synth::LoadMotion(a.motion, model);
  synth::SynthOptions options;
  options.out_dir = a.out;
  options.frames = a.frames;
  options.sensor = {a.blur, a.noise};
  options.digitise_noise_px = a.digitise_noise;
  options.seed = a.seed;
  options.body.capsule_fraction = a.capsule;
  options.body.perturbation = a.perturb;
  options.body.seed = a.seed;
  const bool show = !a.quiet && isatty(STDERR_FILENO);
  const synth::SynthResult r = synth::WriteSynthSequence(scene, model, motion, options,
                                                         show ? PrintSynthProgress : std::function<void(int, int)>());
  if (!a.quiet)
    std::printf("wrote %d frames of %zu cameras at %g frames/s to %s; track with: ellitrack track %s\n", r.frames,
                scene.cameras.size(), r.fps, a.out.c_str(), r.session_file.c_str());
}

}  // namespace

void AddSynthCommand(CLI::App& app) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand(
      "synth", "Render a synthetic multi-view sequence of a motion, with its truth and a session file");
  cmd->add_option("scene", args->scene, "Scene file (TOML): cameras, lighting, background")->required();
  cmd->add_option("--motion", args->motion, "Pose CSV (frame,time,DoF...,score) of the motion")->required();
  cmd->add_option("--out", args->out, "Output folder")->check(NonEmptyPath())->required();
  cmd->add_option("--noise", args->noise, "Pixel noise sigma, grey levels of 255 (default 2)");
  cmd->add_option("--blur", args->blur, "Gaussian blur sigma, pixels (default 0.5; 0 = none)");
  cmd->add_option("--seed", args->seed, "Random seed of the pixel noise, the target body's perturbation and the digitising (default 1)");
  cmd->add_option("--frames", args->frames, "Motion rows A:B to render (default all)")
      ->check(NonEmpty("A:B"));
  cmd->add_option("--model", args->model, "Body model (default: the installed adult model)");
  cmd->add_option("--scale", args->scale, "Scale of every image size and focal length (default 1; e.g. 0.25 to preview)");
  cmd->add_option("--digitise-noise", args->digitise_noise, "Noise sigma of the digitised joint centres, px (default 1)");
  cmd->add_option("--capsule", args->capsule, "Target body: capsule fraction (default 0.5; 0 = ellipsoids)");
  cmd->add_option("--perturb", args->perturb, "Target body: relative perturbation of each solid's scales (default 0.03)");
  cmd->add_flag("--quiet", args->quiet, "No progress and no closing line");
  cmd->callback([args] { Run(*args); });
}

}  // namespace ellitrack::app
