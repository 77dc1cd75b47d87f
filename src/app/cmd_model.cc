// `ellitrack model MODEL.toml [--yeadon FILE] [--stature M] [--mass KG]
//  [--out FILE] [--json] [--preview PNG [--set DOF=VALUE ...]]`: builds the
// requested body model (body::PrepareModel) and prints its segments, solids,
// DoF names with limits, segment lengths, volumes, masses and total mass
// (README, "The body model"). --preview draws the pose (zero pose plus the
// --set values, degrees / metres) from the front (+x) and the left (+y) with
// the engine's renderer (its CPU twin, pixel-identical to the GPU up to rounding).
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <string>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "body/kinematics.h"
#include "body/model_io.h"
#include "body/summary.h"
#include "core/error.h"
#include "core/folder.h"
#include "engine/cpu_engine.h"
#include "engine/synthetic_scene.h"
#include "track/toml_fields.h"  // ShortestDouble

namespace ellitrack::app {
namespace {

// Front and left views of `pose`, side by side, `height` pixels tall, over light grey.
cv::Mat RenderPreview(const body::BodyModel& model, const body::Pose& pose, int height) {
  const auto ellipsoids = body::PoseEllipsoids(model, pose);
  glm::dvec3 lo(1e9), hi(-1e9);
  for (const Ellipsoid& e : ellipsoids) {
    const glm::dvec3 c = -(glm::inverse(e.linear) * e.offset);
    lo = glm::min(lo, c), hi = glm::max(hi, c);
  }
  const glm::dvec3 centre = (lo + hi) / 2.0;
  const int width = height * 3 / 4;
  // Solid centres span hi - lo; with ~0.3 m for the solids' own extent, fill ~85 % of the height.
  const double fx = 0.5 * width / std::tan(glm::radians(30.0) / 2.0);
  const double distance = fx * (std::max(hi.z - lo.z, std::max(hi.x - lo.x, hi.y - lo.y)) + 0.3) / (0.85 * height);
  const std::vector<engine::View> views{
      engine::synthetic::LookAtView(centre + glm::dvec3(distance, 0, 0), centre, width, height, 30.0),
      engine::synthetic::LookAtView(centre + glm::dvec3(0, distance, 0), centre, width, height, 30.0)};
  engine::Lighting lighting = engine::synthetic::TwoSpotLights(centre);
  for (auto& l : lighting.lights) l.cone_half_angle_deg = 180.0;  // point lights: even illumination
  lighting.ambient = 0.45;
  const std::vector<cv::Mat> grey(2, cv::Mat(height, width, CV_8UC3, cv::Scalar(232, 232, 232)));
  engine::CpuEngine renderer;
  renderer.SetScene(views, lighting);
  renderer.SetImages(std::make_shared<engine::FrameImages>(views, grey, grey));
  const auto renders = renderer.RenderViews(ellipsoids, ~std::uint64_t{0}, 0);
  cv::Mat sheet(height, 2 * width, CV_8UC3);
  for (int v = 0; v < 2; ++v) {
    const auto& r = renders[static_cast<std::size_t>(v)];
    cv::Mat rgb(r.height, r.width, CV_8UC3, const_cast<std::uint8_t*>(r.model_rgb.data()));
    cv::cvtColor(rgb, sheet(cv::Rect(v * width, 0, width, height)), cv::COLOR_RGB2BGR);
  }
  return sheet;
}

}  // namespace

void AddModelCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "model", "Print a body model (segments, solids, DoF limits, volumes, masses); customise it from "
               "Yeadon's measurements or stature and mass and write it out");
  struct Options {
    body::ModelRequest request;
    std::string out;
    std::string preview;
    std::vector<std::string> set;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("model", opt->request.model_path, "Model file (TOML), e.g. assets/models/adult.toml")->required();
  cmd->add_option("--yeadon", opt->request.yeadon_path,
                  "Yeadon (1990) measurement file in the yeadon package's format: rebuilds the geometry");
  cmd->add_option("--stature", opt->request.stature_m, "Scale proportionally to this stature (m)")
      ->check(FiniteRange(0.3, 3.0));
  cmd->add_option("--mass", opt->request.mass_kg, "Scale the girths to this total mass (kg)")
      ->check(FiniteRange(1.0, 500.0));
  cmd->add_option("--out", opt->out, "Write the resulting model file (TOML)")->check(NonEmptyPath());
  CLI::Option* preview =
      cmd->add_option("--preview", opt->preview, "Write front and left views of the pose (PNG), drawn by the renderer");
  cmd->add_option("--set", opt->set, "DOF=VALUE for the preview pose (degrees, metres), e.g. l_knee_flexion=60")
      ->delimiter(',')
      ->needs(preview);
  cmd->add_flag("--json", opt->json, "Print the summary as JSON");
  cmd->callback([opt] {
    const body::PreparedModel m = body::PrepareModel(opt->request);
    body::Pose pose = body::ZeroPose(m.model);  // the preview pose; checked before anything is printed
    std::set<int> set_dofs;
    for (const std::string& kv : opt->set) {
      const auto eq = kv.find('=');
      const int dof = eq == std::string::npos ? -1 : body::FindDof(m.model, kv.substr(0, eq));
      char* end = nullptr;
      const double value = dof < 0 ? 0.0 : std::strtod(kv.c_str() + eq + 1, &end);
      if (dof < 0 || end == kv.c_str() + eq + 1 || *end != '\0' || !std::isfinite(value))
        throw InvalidArgument("--set " + kv + ": expected DOF=VALUE with a DoF name of the model and a number");
      const body::Limits l = body::DofLimits(m.model)[static_cast<std::size_t>(dof)];
      if (value < l.min || value > l.max)  // only the DoF set: a model's limits need not hold its zero pose
        throw InvalidArgument("--set " + kv + ": outside the model's limits " + track::ShortestDouble(l.min) + " .. " +
                              track::ShortestDouble(l.max));
      if (!set_dofs.insert(dof).second) throw InvalidArgument("--set " + kv + ": that DoF is set twice");
      pose.dof[static_cast<std::size_t>(dof)] = value;
    }
    // Files to write: their folders must exist, checked before anything is printed.
    if (!opt->out.empty()) RequireParentFolder(opt->out, "--out");
    if (!opt->preview.empty()) RequireParentFolder(opt->preview, "--preview");
    if (!opt->preview.empty()) {  // checked before anything is printed or written
      std::string ext = std::filesystem::path(opt->preview).extension().string();
      for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (ext != ".png") throw InputError(opt->preview, "--preview", "must name a .png file");
      if (std::filesystem::is_directory(opt->preview)) throw InputError(opt->preview, "--preview", "is a folder");
    }
    if (opt->json) {
      std::cout << body::SummaryJson(m.model, m.warnings) << "\n";
    } else {
      std::cout << body::FormatSummary(m.model, m.warnings);
    }
    if (!opt->out.empty()) body::SaveModel(m.model, opt->out);
    if (!opt->preview.empty()) {
      if (!cv::imwrite(opt->preview, RenderPreview(m.model, pose, 480)))
        throw InputError(opt->preview, "", "cannot write the preview image");
    }
  });
}

}  // namespace ellitrack::app
