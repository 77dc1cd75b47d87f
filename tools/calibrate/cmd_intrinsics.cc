// ellitrack-calibrate intrinsics: chessboard images -> K and distortion,
// with a reason for every rejected image; optional comparison with another
// calibration of the same camera.
#include <set>
#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>

#include "camera/calib_toml.h"
#include "camera/calibration_io.h"
#include "camera/chessboard.h"
#include "commands.h"
#include "common.h"
#include "core/error.h"

namespace ellitrack::calibrate {
namespace {

struct IntrinsicsOptions {
  std::vector<std::string> images;
  std::string dir;
  std::string corners;
  double square_m = 0.0;
  std::string name;
  std::string out;
  std::string compare;
  double max_blur = 0.15;
  bool k3 = false;
};

std::vector<std::string> ListImages(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw InputError(dir, "", "not a directory");
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp" || ext == ".tif" || ext == ".tiff") {
      out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw InputError(dir, "", "no images (.jpg, .png, .bmp, .tif)");
  return out;
}

void Compare(const camera::IntrinsicsResult& r, const camera::Camera& other, const std::string& file) {
  const camera::Camera& mine = r.camera;
  std::cout << "\ncomparison with " << file << " (" << other.name << "):\n"
            << "      checkerboard (+- 1 sd)        other   difference\n";
  auto row = [](const std::string& what, double a, double sd, double b, int digits) {
    std::cout << "  " << what << "  " << Fixed(a, digits) << " +- " << Fixed(sd, digits) << "   " << Fixed(b, digits)
              << "   " << Fixed(a - b, digits) << "\n";
  };
  row("fx", mine.fx, r.stddev[0], other.fx, 2);
  row("fy", mine.fy, r.stddev[1], other.fy, 2);
  row("cx", mine.cx, r.stddev[2], other.cx, 2);
  row("cy", mine.cy, r.stddev[3], other.cy, 2);
  const char* d[5] = {"k1", "k2", "p1", "p2", "k3"};
  for (size_t i = 0; i < 5; ++i) row(d[i], mine.distortion[i], r.stddev[4 + i], other.distortion[i], 5);
  if (mine.width != other.width || mine.height != other.height) {
    std::cout << "  note: image sizes differ (" << mine.width << "x" << mine.height << " vs " << other.width << "x"
              << other.height << ")\n";
  }
}

void Run(const IntrinsicsOptions& o) {
  using namespace camera;
  std::vector<std::string> images = o.images;
  if (!o.dir.empty()) {
    const auto listed = ListImages(o.dir);
    images.insert(images.end(), listed.begin(), listed.end());
  }
  {  // an image given by --images and found again by --dir counts once (the first place it appears)
    std::set<std::string> seen;
    std::vector<std::string> unique;
    std::error_code ec;
    for (const std::string& image : images) {
      const std::filesystem::path canonical = std::filesystem::weakly_canonical(image, ec);
      if (seen.insert(ec ? image : canonical.string()).second) unique.push_back(image);
    }
    images = std::move(unique);
  }
  if (images.empty()) throw InputError("command line", "--images", "give chessboard images (--images or --dir)");
  if (!o.out.empty()) CheckOutputFile(o.out, "--out", ".toml");  // before the corner search
  const BoardSpec board = ParseBoard(o.corners, o.square_m, "command line");
  camera::IntrinsicsOptions options;
  options.max_edge_fraction = o.max_blur;
  options.fix_k3 = !o.k3;
  const IntrinsicsResult r = CalibrateIntrinsics(images, board, o.name, options);
  std::cout << "chessboard " << board.corners_x << "x" << board.corners_y << " inner corners, " << Fixed(board.square_m * 1000, 1)
            << " mm squares\n";
  int used = 0;
  for (const ImageReport& im : r.images) {
    std::cout << "  " << (im.used ? "used     " : "REJECTED ") << im.path;
    if (im.used) {
      ++used;
      std::cout << "  (view rms " << Fixed(im.view_rms_px) << " px, edges " << Fixed(im.edge_width_px) << " px, tilt "
                << Fixed(im.tilt_deg, 0) << " deg)";
    } else {
      std::cout << ": " << im.reason;
    }
    std::cout << "\n";
  }
  std::cout << used << " of " << r.images.size() << " images used, rms " << Fixed(r.rms_px, 3) << " px\n";
  PrintCamera(r.camera);
  if (!o.compare.empty()) {
    const CameraSet others = ReadCalibration(o.compare, FormatFromPath(o.compare));
    Compare(r, others[FindCamera(others, o.name, o.compare)], o.compare);
  }
  if (!o.out.empty()) {
    WriteCalibToml(o.out, {r.camera});
    std::cout << "wrote " << o.out << " (intrinsics; the pose is the identity)\n";
  }
}

}  // namespace

void AddIntrinsicsCommand(CLI::App& app) {
  auto o = std::make_shared<IntrinsicsOptions>();
  CLI::App* cmd = app.add_subcommand("intrinsics", "intrinsic calibration from chessboard images");
  cmd->add_option("--images", o->images, "chessboard images");
  cmd->add_option("--dir", o->dir, "directory of chessboard images");
  cmd->add_option("--corners", o->corners, "inner corners WxH, e.g. 4x7")->required();
  cmd->add_option("--square", o->square_m, "square side in metres, e.g. 0.06")->required();
  cmd->add_option("--name", o->name, "camera name")->required()->check(CLI::Validator(
      [](std::string& text) { return text.empty() ? std::string("must not be empty") : std::string(); }, "NAME"));
  cmd->add_option("--out", o->out, "Calib.toml to write (identity pose)");
  cmd->add_option("--compare", o->compare, "another calibration holding the same camera name (any format)");
  cmd->add_option("--max-blur", o->max_blur, "reject images whose edges are wider than this fraction of a square")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& text) {  // CLI::Range lets nan through
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            return end != text.c_str() && *end == '\0' && v > 0 && v <= 1 ? std::string() : std::string("must be in (0, 1]");
          },
          "FRACTION"));
  cmd->add_flag("--k3", o->k3, "also estimate k3 (needs many well-spread images)");
  cmd->callback([o] { Run(*o); });
}

}  // namespace ellitrack::calibrate
