// ellitrack-calibrate check CALIB: reprojection report of digitised control
// points and annotated PNGs (measured vs reprojected points, world axes).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include <opencv2/imgcodecs.hpp>

#include "camera/calibration_io.h"
#include "camera/reprojection.h"
#include "commands.h"
#include "common.h"
#include "core/error.h"
#include "core/folder.h"

namespace ellitrack::calibrate {
namespace {

struct CheckOptions {
  std::string calib, from;
  std::vector<std::string> sizes;
  std::string points3d;
  std::vector<std::string> points2d;  // NAME=file
  std::vector<std::string> images;    // NAME=file
  std::string out_dir = ".";
  double axis_length = 1.0;
};

void Run(const CheckOptions& o) {
  using namespace camera;
  CalibReadOptions read;
  for (const std::string& s : o.sizes) read.sizes.push_back(ParseSize(s, "command line", "--size"));
  const CalibFormat format = o.from.empty() ? FormatFromPath(o.calib) : ParseCalibFormat(o.from, "command line", "--from");
  const CameraSet cameras = ReadCalibration(o.calib, format, read);
  std::cout << "calibration " << o.calib << ": " << cameras.size() << " cameras\n";
  for (const Camera& c : cameras) PrintCamera(c);
  const std::vector<ControlPoint> control = o.points3d.empty() ? std::vector<ControlPoint>{} : ReadControlPoints(o.points3d);
  const auto points2d = ParseNamed(o.points2d, "--points2d");
  if (!points2d.empty() && control.empty()) throw InputError("command line", "--points2d", "needs --points3d");
  std::map<std::string, CameraReport> reports;
  for (const auto& [name, file] : points2d) {
    const Camera& c = cameras[FindCamera(cameras, name, o.calib, "--points2d")];
    const CameraReport r = ReprojectionReport(c, control, ReadImagePoints(file), file);
    std::cout << "\nreprojection, camera " << name << " (" << file << "):\n";
    for (const PointResidual& p : r.points) {
      std::cout << "  " << p.name << ": measured (" << Fixed(p.measured.x, 1) << ", " << Fixed(p.measured.y, 1) << ")";
      if (p.in_front) {
        std::cout << " reprojected (" << Fixed(p.projected.x, 1) << ", " << Fixed(p.projected.y, 1) << ") error "
                  << Fixed(p.error_px) << " px\n";
      } else {
        std::cout << " BEHIND THE CAMERA\n";
      }
    }
    std::cout << "  rms " << Fixed(r.rms_px) << " px, max " << Fixed(r.max_px) << " px\n";
    reports[name] = r;
  }
  if (!o.images.empty()) CreateFolder(o.out_dir, "--out-dir");
  for (const auto& [name, file] : ParseNamed(o.images, "--image")) {
    const Camera& c = cameras[FindCamera(cameras, name, o.calib, "--image")];
    const cv::Mat image = cv::imread(file, cv::IMREAD_COLOR);
    if (image.empty()) throw InputError(file, "", "cannot read image");
    if (image.cols != c.width || image.rows != c.height) {
      throw InputError(file, "", "image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                     " but camera '" + name + "' is calibrated for " + std::to_string(c.width) + "x" +
                                     std::to_string(c.height));
    }
    const auto it = reports.find(name);
    const cv::Mat drawn = DrawCheck(c, image, control, it == reports.end() ? nullptr : &it->second, o.axis_length);
    const std::string out = (std::filesystem::path(o.out_dir) / ("check_" + name + ".png")).string();
    if (!cv::imwrite(out, drawn)) throw InputError(out, "", "cannot write image");
    std::cout << "wrote " << out << "\n";
  }
}

}  // namespace

void AddCheckCommand(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand("check", "reprojection report and annotated images for a calibration");
  cmd->add_option("calib", o->calib, "calibration (.toml, .qca.txt, intri.yml, .csv)")->required();
  cmd->add_option("--from", o->from, "calibration format when the extension does not say");
  cmd->add_option("--size", o->sizes, "WxH image size(s) for a DLT CSV calibration");
  cmd->add_option("--points3d", o->points3d, "control points CSV: name,X,Y,Z (metres)");
  cmd->add_option("--points2d", o->points2d, "NAME=file: digitised name,u,v (pixels) for camera NAME");
  cmd->add_option("--image", o->images, "NAME=file: image of camera NAME to annotate");
  cmd->add_option("--out-dir", o->out_dir, "directory for check_<camera>.png")->capture_default_str();
  cmd->add_option("--axis-length", o->axis_length, "length of the drawn world axes, metres")
      ->capture_default_str()
      ->check([](const std::string& text) {
        double v = 0;
        try {
          v = std::stod(text);
        } catch (const std::exception&) {
        }
        return v > 0 && std::isfinite(v) ? std::string() : "must be a positive length in metres, got '" + text + "'";
      });
  cmd->callback([o] { Run(*o); });
}

}  // namespace ellitrack::calibrate
