#include "synth/synth.h"

#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include "body/kinematics.h"
#include "camera/camera.h"
#include "camera/points_csv.h"
#include "common/temp_dir.h"
#include "core/error.h"
#include "io/image_file.h"
#include "io/result_csv.h"
#include "track/session.h"
#include "track/session_inputs.h"
#include "synth_test_util.h"

namespace ellitrack::synth {
namespace {

namespace fs = std::filesystem;

TEST_CASE("the writer makes a sequence whose session.toml the tracker loads as is") {
  test_support::TempDir dir;
  testing::WriteTestMotion(dir.File("m.csv"), 4, 50.0);
  const Scene scene = testing::PaperScene(0.125);  // 96 x 72
  const Motion motion = LoadMotion(dir.File("m.csv"), testing::Adult());
  SynthOptions options;
  options.out_dir = dir.File("out");
  options.frames = "1:4";
  std::vector<int> progress;
  const SynthResult r =
      WriteSynthSequence(scene, testing::Adult(), motion, options, [&](int done, int) { progress.push_back(done); });
  CHECK(r.frames == 3);
  CHECK(r.fps == 50.0);
  CHECK(progress == std::vector<int>{1, 2, 3});
  for (const char* cam : {"front", "side", "top"}) {
    for (int k = 0; k < 3; ++k) CHECK(fs::exists(dir.File("out/" + std::string(cam) + "/000" + std::to_string(k) + ".png")));
    CHECK_FALSE(fs::exists(dir.File("out/" + std::string(cam) + "/0003.png")));
    CHECK(io::ReadImageRgb8(dir.File("out/background/" + std::string(cam) + ".png")).size() == cv::Size(96, 72));
    CHECK(camera::ReadImagePoints(dir.File("out/digitised/" + std::string(cam) + ".csv")).size() >= 10);
  }
  const io::PoseTable truth = io::ReadPoseCsv(dir.File("out/truth.csv"));
  REQUIRE(truth.rows.size() == 3);
  CHECK(truth.rows[0].frame == 0);
  CHECK(truth.rows[2].time == Approx(0.04));
  CHECK(truth.rows[1].dof[2] == Approx(testing::TestPose(2).dof[2]));  // motion row 2
  CHECK(io::ReadJointsCsv(dir.File("out/joints.csv")).rows.size() == 3);

  const track::Session s = track::LoadSession(r.session_file, "/nonexistent/model.toml");
  REQUIRE(s.cameras.size() == 3);
  CHECK(s.cameras[1].name == "side");
  CHECK(s.fps == 50.0);
  CHECK(s.frames == "0:3");
  CHECK(s.score.weights.background);
  CHECK(s.lighting.lights.size() == 2);
  CHECK(s.lighting.lights[0].position_world == scene.lighting.lights[0].position_world);
  CHECK(s.output.folder == dir.File("out/track"));
  CHECK(body::DofNames(s.model) == body::DofNames(testing::Adult()));
  track::SessionInputs inputs(s);
  CHECK(inputs.frame_count() == 3);
  CHECK(inputs.backgrounds().size() == 3);
  CHECK(inputs.views()[2].width == 96);
  CHECK(inputs.views()[2].fx == Approx(SceneViews(scene)[2].fx));
  // The digitised points (1 px noise at 96 x 72, i.e. ~3 cm) triangulate to
  // an initial pose near the truth.
  const body::Pose start = track::InitialPose(s, inputs.cameras());
  const auto truth_joints = body::JointCentres(testing::Adult(), testing::TestPose(1));
  const auto start_joints = body::JointCentres(testing::Adult(), start);
  CHECK(glm::length(truth_joints[0] - start_joints[0]) < 0.1);

  // Frames are seeded by (seed, motion row, camera): motion row 2 alone is the same image.
  SynthOptions one = options;
  one.out_dir = dir.File("one");
  one.frames = "2:3";
  WriteSynthSequence(scene, testing::Adult(), motion, one);
  CHECK(cv::norm(io::ReadImageRgb8(dir.File("one/top/0000.png")), io::ReadImageRgb8(dir.File("out/top/0001.png")),
                 cv::NORM_INF) == 0);
  CHECK(cv::norm(io::ReadImageRgb8(dir.File("one/top/0000.png")), io::ReadImageRgb8(dir.File("out/top/0000.png")),
                 cv::NORM_INF) > 0);
  CHECK(cv::norm(io::ReadImageRgb8(dir.File("one/background/top.png")),
                 io::ReadImageRgb8(dir.File("out/background/top.png")), cv::NORM_INF) == 0);
}

TEST_CASE("writer errors") {
  test_support::TempDir dir;
  testing::WriteTestMotion(dir.File("m.csv"), 2);
  const Motion motion = LoadMotion(dir.File("m.csv"), testing::Adult());
  SynthOptions options;
  options.out_dir = dir.File("out");
  options.frames = "0:5";
  CHECK_THROWS_AS(WriteSynthSequence(testing::PaperScene(0.125), testing::Adult(), motion, options), Error);
  options.frames.assign(1, ':');
  options.digitise_noise_px = -1;
  CHECK_THROWS_AS(WriteSynthSequence(testing::PaperScene(0.125), testing::Adult(), motion, options), InvalidArgument);
  // Cameras that make no usable calibration (focal length below a pixel):
  // the scene is named, and nothing is written.
  options.digitise_noise_px = 0;
  Scene tiny = testing::PaperScene(0.125);
  tiny.cameras[0].focal_px = 0.5;
  CHECK_THROWS_WITH(WriteSynthSequence(tiny, testing::Adult(), motion, options),
                    Catch::Matchers::Contains(tiny.file + ": camera: makes an unusable calibration") &&
                        Catch::Matchers::Contains("focal"));
  CHECK_FALSE(std::filesystem::exists(options.out_dir));
  // Images too small for the pyramid.
  const Scene small = ScaledScene(testing::PaperScene(1.0), 0.01);
  CHECK_THROWS_WITH(WriteSynthSequence(small, testing::Adult(), motion, options),
                    Catch::Matchers::Contains(small.file + ": camera[0] (") &&
                        Catch::Matchers::Contains(" pixels (after --scale): at least 16x16 needed"));
  CHECK_FALSE(std::filesystem::exists(options.out_dir));
  // A camera aimed away from the body (its digitised file would be empty).
  Scene away = testing::PaperScene(0.125);
  away.cameras[1].look_at = away.cameras[1].position + (away.cameras[1].position - away.cameras[1].look_at);
  CHECK_THROWS_WITH(WriteSynthSequence(away, testing::Adult(), motion, options),
                    away.file + ": camera[1] (" + away.cameras[1].name +
                        "): sees none of the body's joint centres in the first frame (motion row 0): aim it at the body");
  CHECK_FALSE(std::filesystem::exists(options.out_dir));
  // The same through a strong barrel lens aimed 62 degrees beside the body:
  // the lens's polynomial folds back out there and would put joints inside
  // the image (camera::Project), which the lens does not see (ProjectSeen).
  Scene folded = testing::PaperScene(0.125);
  folded.cameras[2].position.y += 16.5;
  folded.cameras[2].look_at.y += 16.5;
  folded.cameras[2].distortion = {-0.25, 0.2, -0.001, 0.0012, -0.05};
  const camera::Camera lens = SceneCameras(folded)[2];
  int folded_in = 0;
  for (const glm::dvec3& x : body::JointCentres(testing::Adult(), motion.poses[0])) {
    const auto uv = camera::Project(lens, x);
    folded_in += uv && uv->x >= 0 && uv->y >= 0 && uv->x <= lens.width - 1 && uv->y <= lens.height - 1 ? 1 : 0;
    CHECK_FALSE(camera::ProjectSeen(lens, x).has_value());
  }
  CHECK(folded_in > 0);
  CHECK_THROWS_WITH(WriteSynthSequence(folded, testing::Adult(), motion, options),
                    Catch::Matchers::Contains("camera[2] (top): sees none of the body's joint centres"));
  CHECK_FALSE(std::filesystem::exists(options.out_dir));
  // A folder holding a track's results.
  std::filesystem::create_directories(options.out_dir);
  std::ofstream(options.out_dir + "/summary.json") << "{}";
  CHECK_THROWS_WITH(WriteSynthSequence(testing::PaperScene(0.125), testing::Adult(), motion, options),
                    Catch::Matchers::StartsWith(options.out_dir + "/summary.json: --out: the folder holds a track's results"));
  CHECK_FALSE(std::filesystem::exists(options.out_dir + "/truth.csv"));
}

}  // namespace
}  // namespace ellitrack::synth
