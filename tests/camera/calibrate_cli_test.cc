// End-to-end tests of the ellitrack-calibrate binary (tools/calibrate):
// exit codes, one-line errors, files written.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "camera/calib_toml.h"
#include "camera/points_csv.h"
#include "shared_dir.h"
#include "synthetic.h"
#include "temp_dir.h"

using namespace ellitrack;
using namespace ellitrack::camera;

namespace {
struct Result {
  int code;
  std::string out;
  std::string err;
};

Result Run(const testing::TempDir& dir, const std::string& args) {
  const std::string cmd = std::string(ELLITRACK_CALIBRATE_BIN) + " " + args + " >" + dir.File("stdout.txt") + " 2>" +
                          dir.File("stderr.txt");
  const int status = std::system(cmd.c_str());
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  return {WEXITSTATUS(status), slurp(dir.File("stdout.txt")), slurp(dir.File("stderr.txt"))};
}

// Writes control points and two cameras' digitised points (0.3 px noise).
std::vector<Camera> WriteScene(const testing::TempDir& dir, int n_points) {
  const std::vector<Camera> truths = {testing::LookAt("left", {3.5, 1.0, 1.6}, {0, 0, 1}, 1000, 1280, 720),
                                      testing::LookAt("right", {1.0, -3.5, 2.0}, {0, 0, 1}, 1000, 1280, 720)};
  const auto pts = testing::ControlVolume(n_points, 3, 1.0, 2.0);
  std::vector<ControlPoint> control;
  for (size_t i = 0; i < pts.size(); ++i) {
    std::string name = "m";
    name += std::to_string(i);
    control.push_back({name, pts[i]});
  }
  WriteControlPoints(dir.File("control.csv"), control);
  for (size_t c = 0; c < truths.size(); ++c) {
    const auto px = testing::AddNoise(ProjectAll(truths[c], pts), 0.3, 9 + static_cast<unsigned>(c));
    std::vector<ImagePoint> image;
    for (size_t i = 0; i < pts.size(); ++i) image.push_back({control[i].name, px[i]});
    WriteImagePoints(dir.File(truths[c].name + ".csv"), image);
  }
  return truths;
}

bool OneLine(const std::string& s) { return !s.empty() && s.find('\n') == s.size() - 1; }
}  // namespace

TEST_CASE("calibrate dlt writes Calib.toml and DLT CSV and reports residuals") {
  testing::TempDir dir;
  const auto truths = WriteScene(dir, 16);
  const Result r = Run(dir, "dlt --control " + dir.File("control.csv") + " --camera left=" + dir.File("left.csv") +
                                " --camera right=" + dir.File("right.csv") + " --size 1280x720 --out " +
                                dir.File("Calib.toml") + " --dlt-out " + dir.File("dlt.csv"));
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("leave-one-point-out") && Catch::Contains("rms"));
  const CameraSet cams = ReadCalibToml(dir.File("Calib.toml"));
  REQUIRE(cams.size() == 2);
  CHECK(glm::length(cams[0].Centre() - truths[0].Centre()) < 0.02);
  CHECK_THAT(r.out, !Catch::Contains("are the control points in metres"));

  {  // The same control points in millimetres: the cameras come out kilometres away, and it says so.
    std::vector<ControlPoint> mm = ReadControlPoints(dir.File("control.csv"));
    for (ControlPoint& p : mm) p.xyz *= 1000.0;
    WriteControlPoints(dir.File("control_mm.csv"), mm);
    const Result in_mm = Run(dir, "dlt --control " + dir.File("control_mm.csv") + " --camera left=" +
                                      dir.File("left.csv") + " --size 1280x720 --out " + dir.File("mm.toml"));
    INFO(in_mm.out << in_mm.err);
    CHECK(in_mm.code == 0);
    CHECK_THAT(in_mm.out, Catch::Contains("CHECK camera left is") && Catch::Contains("are the control points in metres?"));
  }

  // convert the DLT CSV back and check it.
  const Result conv = Run(dir, "convert " + dir.File("dlt.csv") + " " + dir.File("back.toml") +
                                   " --size 1280x720 --names left,right");
  INFO(conv.out << conv.err);
  REQUIRE(conv.code == 0);
  const Result check = Run(dir, "check " + dir.File("back.toml") + " --points3d " + dir.File("control.csv") +
                                    " --points2d left=" + dir.File("left.csv") + " --out-dir " + dir.File("png"));
  INFO(check.out << check.err);
  REQUIRE(check.code == 0);
  CHECK_THAT(check.out, Catch::Contains("reprojection, camera left"));
}

TEST_CASE("calibrate check draws a PNG for an image") {
  testing::TempDir dir;
  WriteScene(dir, 12);
  REQUIRE(Run(dir, "dlt --control " + dir.File("control.csv") + " --camera left=" + dir.File("left.csv") +
                       " --size 1280x720 --out " + dir.File("Calib.toml"))
              .code == 0);
  cv::imwrite(dir.File("left.png"), cv::Mat(720, 1280, CV_8UC3, cv::Scalar(60, 60, 60)));
  const Result r = Run(dir, "check " + dir.File("Calib.toml") + " --points3d " + dir.File("control.csv") +
                                " --points2d left=" + dir.File("left.csv") + " --image left=" + dir.File("left.png") +
                                " --out-dir " + dir.File("out"));
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  const cv::Mat png = cv::imread(dir.File("out/check_left.png"));
  REQUIRE(png.size() == cv::Size(1280, 720));
  CHECK(cv::norm(png, cv::Mat(720, 1280, CV_8UC3, cv::Scalar(60, 60, 60))) > 0.0);
}

TEST_CASE("calibrate fails with one line and a non-zero exit on bad input") {
  testing::TempDir dir;
  WriteScene(dir, 5);
  Result r = Run(dir, "dlt --control " + dir.File("control.csv") + " --camera left=" + dir.File("left.csv") +
                          " --size 1280x720 --out " + dir.File("Calib.toml"));
  CHECK(r.code == 1);
  CHECK(OneLine(r.err));
  CHECK_THAT(r.err, Catch::Contains("left.csv: points: a DLT needs at least 6"));

  std::ofstream(dir.File("flat.csv")) << "a,0,0,0\nb,1,0,0\nc,0,1,0\nd,1,1,0\ne,0.5,0.2,0\nf,0.2,0.7,0\n";
  std::ofstream(dir.File("flat_img.csv")) << "a,10,10\nb,100,10\nc,10,100\nd,100,100\ne,50,30\nf,30,70\n";
  r = Run(dir, "dlt --control " + dir.File("flat.csv") + " --camera c=" + dir.File("flat_img.csv") +
                   " --size 640x480 --out " + dir.File("x.toml"));
  CHECK(r.code == 1);
  CHECK(OneLine(r.err));
  CHECK_THAT(r.err, Catch::Contains("coplanar"));

  r = Run(dir, "convert " + dir.File("nothing.toml") + " " + dir.File("out.toml"));
  CHECK(r.code == 1);
  CHECK(OneLine(r.err));
  CHECK_THAT(r.err, Catch::Contains("nothing.toml"));

  r = Run(dir, "convert " + testing::DemoCalibrationDir() + "/Calib.qca.txt " + dir.File("out.qca.txt"));
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("import-only"));

  // Outputs are checked before the fit: nothing is written when one cannot be.
  WriteScene(dir, 12);
  const std::string dlt = "dlt --control " + dir.File("control.csv") + " --camera left=" + dir.File("left.csv") +
                          " --size 1280x720 --out ";
  r = Run(dir, dlt + dir.File("o2.toml") + " --dlt-out " + dir.File("no_folder/d.csv"));
  CHECK(r.code == 1);
  CHECK(OneLine(r.err));
  CHECK_THAT(r.err, Catch::Contains(dir.File("no_folder/d.csv") + ": --dlt-out: its folder " + dir.File("no_folder") +
                                    " does not exist"));
  CHECK_FALSE(std::filesystem::exists(dir.File("o2.toml")));
  CHECK(r.out.find("residuals") == std::string::npos);  // no fit ran
  r = Run(dir, dlt + dir.File("o.yml"));
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("o.yml: --out: must name a .toml file (other formats: ellitrack-calibrate convert)"));
  CHECK_FALSE(std::filesystem::exists(dir.File("o.yml")));
  r = Run(dir, dlt + dir.File("missing/o.toml"));
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("--out: its folder ") && Catch::Contains("missing does not exist"));

  // Usage errors too: one line, exit 1.
  r = Run(dir, "check " + dir.File("x.toml") + " --axis-length nan");
  CHECK(r.code == 1);
  CHECK(OneLine(r.err));
  CHECK_THAT(r.err, Catch::Contains("--axis-length: must be a positive length in metres, got 'nan'"));

  r = Run(dir, "intrinsics --dir " + dir.path() + " --corners 4x7 --square 0.06 --name cam --max-blur nan");
  CHECK(r.code == 1);
  CHECK(OneLine(r.err));
  CHECK_THAT(r.err, Catch::Contains("--max-blur: must be in (0, 1]"));
  {  // an image named by --images and found by --dir counts once; a malformed --corners says what it wants
    const std::string boards = dir.File("boards");
    std::filesystem::create_directories(boards);
    for (const char* name : {"a.png", "b.png"}) cv::imwrite(boards + "/" + name, cv::Mat(48, 64, CV_8UC3, cv::Scalar(128, 128, 128)));
    r = Run(dir, "intrinsics --images " + boards + "/a.png --dir " + boards + " --corners 4x7 --square 0.06 --name cam");
    CHECK(r.code == 1);
    const std::string once = boards + "/a.png: board not found";
    CHECK(r.err.find(once) != std::string::npos);
    CHECK(r.err.find(once, r.err.find(once) + 1) == std::string::npos);
    r = Run(dir, "intrinsics --dir " + boards + " --corners 4by7 --square 0.06 --name cam");
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("--corners: expected inner corners as COLSxROWS (e.g. 4x7), got '4by7'"));
  }
  r = Run(dir, "intrinsics --dir " + dir.path() + " --corners 4x7 --square 0.06 --name ''");
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("--name: must not be empty"));

  // An unknown camera name names the option it came from.
  WriteScene(dir, 12);
  REQUIRE(Run(dir, "dlt --control " + dir.File("control.csv") + " --camera left=" + dir.File("left.csv") +
                       " --size 1280x720 --out " + dir.File("Calib.toml"))
              .code == 0);
  r = Run(dir, "check " + dir.File("Calib.toml") + " --image back=" + dir.File("left.png"));
  CHECK(r.code == 1);
  CHECK(OneLine(r.err));
  CHECK_THAT(r.err, Catch::Contains(dir.File("Calib.toml") + ": --image: no camera named 'back' (cameras: left)"));

  // An output folder that cannot be made: one line naming it, not an abort.
  std::ofstream(dir.File("afile")) << "x";
  cv::imwrite(dir.File("left.png"), cv::Mat(720, 1280, CV_8UC3, cv::Scalar(60, 60, 60)));
  r = Run(dir, "check " + dir.File("Calib.toml") + " --image left=" + dir.File("left.png") + " --out-dir " +
                   dir.File("afile"));
  CHECK(r.code == 1);
  CHECK(OneLine(r.err));
  CHECK_THAT(r.err, Catch::Contains(dir.File("afile") + ": --out-dir: cannot create the folder"));
}

TEST_CASE("calibrate convert imports the demo Qualisys file") {
  testing::TempDir dir;
  const Result r = Run(dir, "convert " + testing::DemoCalibrationDir() + "/Calib.qca.txt " + dir.File("Calib.toml"));
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  CHECK(ReadCalibToml(dir.File("Calib.toml")).size() == 4);
  REQUIRE(Run(dir, "convert " + dir.File("Calib.toml") + " " + dir.File("intri.yml")).code == 0);
  REQUIRE(Run(dir, "convert " + dir.File("intri.yml") + " " + dir.File("again.toml")).code == 0);
  CHECK(ReadCalibToml(dir.File("again.toml"))[3].name == "cam04");
}
