// ellitrack-calibrate dlt: DLT + Levenberg–Marquardt calibration from
// digitised control points, per-point residuals, leave-one-out 3D error.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "camera/calib_toml.h"
#include "camera/calibration_io.h"
#include "camera/dlt_calibration.h"
#include "camera/dlt_csv.h"
#include "commands.h"
#include "common.h"
#include "core/error.h"

namespace ellitrack::calibrate {
namespace {

// Distance from the world origin (metres) beyond which `dlt` asks whether
// the control points were given in metres (a lab camera is within ~100 m).
constexpr double kFarCameraM = 1000.0;

struct DltOptions {
  std::string control;
  std::vector<std::string> cameras;       // NAME=points.csv
  std::string size;                       // WxH for every camera
  std::vector<std::string> camera_sizes;  // NAME=WxH
  std::string model = "restricted";
  std::string out;
  std::string dlt_out;
};

void Run(const DltOptions& o) {
  using namespace camera;
  const CameraModel model = ParseCameraModel(o.model, "command line", "--model");
  CheckOutputFile(o.out, "--out", ".toml");  // before the fit: an output that cannot be written is known now
  if (!o.dlt_out.empty()) CheckOutputFile(o.dlt_out, "--dlt-out", ".csv");
  const std::vector<ControlPoint> control = ReadControlPoints(o.control);
  const auto sizes = ParseNamed(o.camera_sizes, "--camera-size");
  std::vector<DltCameraInput> inputs;
  for (const auto& [name, file] : ParseNamedOrdered(o.cameras, "--camera")) {
    DltCameraInput in;
    in.name = name;
    in.points_file = file;
    const auto it = sizes.find(name);
    if (it == sizes.end() && o.size.empty()) {
      throw InputError("command line", "--size", "no image size for camera '" + name + "' (--size or --camera-size)");
    }
    const cv::Size s = ParseSize(it != sizes.end() ? it->second : o.size, "command line", "--size");
    in.width = s.width;
    in.height = s.height;
    in.points = ReadImagePoints(file);
    inputs.push_back(std::move(in));
  }
  for (const auto& [name, value] : sizes) {
    bool known = false;
    for (const auto& in : inputs) known = known || in.name == name;
    if (!known) throw InputError("command line", "--camera-size", "no --camera named '" + name + "'");
  }

  CameraSet cameras;
  std::cout << "DLT calibration, " << o.model << " model, " << control.size() << " control points from " << o.control
            << "\n";
  for (const DltCameraInput& in : inputs) {
    const DltCameraResult r = CalibrateOneCamera(control, in, model);
    std::cout << "\ncamera " << in.name << " (" << in.points_file << ", " << r.residuals_px.size() << " points)\n"
              << "  linear DLT: fx " << Fixed(r.dlt_camera.fx) << " fy " << Fixed(r.dlt_camera.fy) << " cx "
              << Fixed(r.dlt_camera.cx) << " cy " << Fixed(r.dlt_camera.cy) << " skew " << Fixed(r.dlt_skew)
              << " px (dropped), rms " << Fixed(Rms(Residuals(r.dlt_camera, r.correspondences.world, r.correspondences.pixels)))
              << " px\n  refined (" << r.iterations << " LM iterations):\n";
    PrintCamera(r.camera);
    std::cout << "  residuals (px):";
    for (size_t i = 0; i < r.residuals_px.size(); ++i) {
      std::cout << (i % 6 == 0 ? "\n   " : "") << " " << r.correspondences.names[i] << " " << Fixed(r.residuals_px[i]);
    }
    std::cout << "\n  rms " << Fixed(r.rms_px) << " px\n";
    // A camera kilometres away is almost always control points in mm or cm.
    if (const double d = glm::length(r.camera.Centre()); d > kFarCameraM)
      std::cout << "  CHECK camera " << in.name << " is " << Fixed(d, 0) << " m from the origin: are the control points "
                << "in metres?\n";
    // Flag likely mis-digitised or mislabelled points.
    std::vector<double> sorted = r.residuals_px;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
    const double limit = std::max(1.0, 3.0 * sorted[sorted.size() / 2]);
    for (size_t i = 0; i < r.residuals_px.size(); ++i) {
      if (r.residuals_px[i] > limit) {
        std::cout << "  CHECK point " << r.correspondences.names[i] << ": residual " << Fixed(r.residuals_px[i])
                  << " px is over 3x the median (mis-digitised or mislabelled?)\n";
      }
    }
    cameras.push_back(r.camera);
  }
  if (inputs.size() >= 2) {
    const auto loo = LeaveOneOut(control, inputs, model);
    std::cout << "\nleave-one-point-out 3D reconstruction error (mm):";
    double s2 = 0.0;
    for (size_t i = 0; i < loo.size(); ++i) {
      std::cout << (i % 5 == 0 ? "\n   " : "") << " " << loo[i].name << " " << Fixed(loo[i].error_mm, 1) << " ("
                << loo[i].cameras << " cams)";
      s2 += loo[i].error_mm * loo[i].error_mm;
    }
    if (!loo.empty()) std::cout << "\n  rms " << Fixed(std::sqrt(s2 / static_cast<double>(loo.size())), 1) << " mm over " << loo.size() << " points\n";
  }
  WriteCalibToml(o.out, cameras);
  std::cout << "\nwrote " << o.out << "\n";
  if (!o.dlt_out.empty()) {
    WriteDltCsv(o.dlt_out, cameras);
    std::cout << "wrote " << o.dlt_out;
    if (model == CameraModel::kFull) std::cout << " (DLT coefficients cannot hold the lens distortion: it is left out)";
    std::cout << "\n";
  }
}

}  // namespace

void AddDltCommand(CLI::App& app) {
  auto o = std::make_shared<DltOptions>();
  CLI::App* cmd = app.add_subcommand("dlt", "calibrate cameras from digitised control points (DLT + refinement)");
  cmd->add_option("--control", o->control, "control points CSV: name,X,Y,Z in metres")->required();
  cmd->add_option("--camera", o->cameras, "NAME=points.csv: digitised name,u,v in pixels (top-left pixel centre 0,0)")
      ->required();
  cmd->add_option("--size", o->size, "image size WxH of every camera");
  cmd->add_option("--camera-size", o->camera_sizes, "NAME=WxH: image size of one camera");
  cmd->add_option("--model", o->model, "restricted (paper: position, orientation, one focal length) or full")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Calib.toml to write")->required();
  cmd->add_option("--dlt-out", o->dlt_out, "DLT coefficient CSV to write (DLTdv / Argus, bottom-left origin)");
  cmd->callback([o] { Run(*o); });
}

}  // namespace ellitrack::calibrate
