#include "track/session.h"

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "camera/points_csv.h"
#include "core/error.h"
#include "io/image_file.h"
#include "session_fixture.h"
#include "track/session_inputs.h"

namespace ellitrack::track {
namespace {

const std::string kDefaultModel = std::string(ELLITRACK_DEFAULT_SOURCE_DIR) + "/assets/models/adult.toml";

Session Parse(const std::string& text) { return ParseSession(text, "/data/s/session.toml", kDefaultModel); }

// The error message of parsing `text`, or "" when it parses.
std::string ParseError(const std::string& text) {
  try {
    Parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kMinimal = "calibration = \"calib/Calib.toml\"\n"
                             "[[camera]]\ninput = \"cam1/%04d.png\"\ndigitised = \"d1.csv\"\n"
                             "[[camera]]\ninput = \"/abs/cam2.mp4\"\ndigitised = \"d2.csv\"\n";

TEST_CASE("a minimal session gets every default, paths relative to the session file") {
  const Session s = Parse(kMinimal);
  CHECK(s.calibration == "/data/s/calib/Calib.toml");
  CHECK_FALSE(s.calibration_format);
  CHECK(s.model_file == kDefaultModel);
  CHECK(s.model.DofCount() == 57);
  CHECK(s.frames == ":");
  CHECK_FALSE(s.fps);
  CHECK_FALSE(s.fields);
  REQUIRE(s.cameras.size() == 2);
  CHECK(s.cameras[0].input == "/data/s/cam1/%04d.png");
  CHECK(s.cameras[1].input == "/abs/cam2.mp4");
  CHECK(s.cameras[0].name.empty());
  CHECK(s.cameras[0].background.empty());
  CHECK(s.cameras[1].digitised == "/data/s/d2.csv");
  CHECK(s.initial.pose_csv.empty());
  CHECK(s.lighting.ambient == 0.25);
  CHECK(s.default_lights);
  CHECK(s.lighting.lights.empty());
  CHECK(s.score.weights.rgb == 1.0);
  CHECK(s.score.weights.norm == 1.0);
  CHECK_FALSE(s.score.weights.background);  // no backgrounds
  CHECK(s.score.uncovered_cost == 0.5);
  CHECK(s.prediction.space == PredictionSpace::kAngles);
  CHECK(s.prediction.max_change_m == 0.0);
  CHECK(s.prediction.max_change_deg == 0.0);
  CHECK(s.prediction.hold.empty());  // every DoF extrapolated, as the paper
  CHECK(s.output.folder == "/data/s/ellitrack_out");
  CHECK(s.output.images.empty());
  CHECK(s.output.montage);
  CHECK(s.output.montage_scale == 0.5);
  CHECK(s.output.sensitivity);
  CHECK(s.refine.passes == 6);
  CHECK(s.refine.first_round == 1);
  CHECK(s.refine.smoothness == (std::vector<double>{0.0, 0.03, 0.1, 1.0}));
  CHECK(s.refine.sweeps == 1);
  CHECK(s.refine.extrapolate_ends);
  CHECK(s.refine.cubic_starts);
  CHECK(s.schedule_text == FormatSchedule(DefaultSchedule(s.model), s.model));
}

TEST_CASE("refine.split: the standard model's default, and what [refine.split] changes") {
  const Session d = Parse(kMinimal);
  std::vector<std::string> turns;
  for (int t : d.refine.split.turns) turns.push_back(body::DofNames(d.model)[static_cast<std::size_t>(t)]);
  CHECK(turns == std::vector<std::string>{"l_shoulder_rotation", "l_elbow_rotation", "l_hip_rotation", "l_knee_rotation",
                                          "r_shoulder_rotation", "r_elbow_rotation", "r_hip_rotation", "r_knee_rotation"});
  REQUIRE(d.refine.split.zero.size() == 10);
  CHECK(d.refine.split.zero[0] == std::pair<int, double>{body::FindDof(d.model, "l_elbow_abduction"), 1.0});
  CHECK(d.refine.split.zero[3] == std::pair<int, double>{body::FindDof(d.model, "l_knee_rotation"), 0.01});
  CHECK(d.refine.split.tolerance == 1.0);
  const Session off = Parse(kMinimal + "[refine.split]\nturns = []\n");
  CHECK(off.refine.split.turns.empty());
  CHECK(off.refine.split.zero.size() == 10);  // only the keys given replace the default
  const Session own = Parse(kMinimal +
                            "[refine.split]\nturns = [\"r_hip_rotation\"]\nzero = { r_knee_rotation = 2.5 }\n"
                            "tolerance = 0\nrange_deg = 45\n");
  CHECK(own.refine.split.turns == std::vector<int>{body::FindDof(own.model, "r_hip_rotation")});
  CHECK(own.refine.split.zero == std::vector<std::pair<int, double>>{{body::FindDof(own.model, "r_knee_rotation"), 2.5}});
  CHECK(own.refine.split.tolerance == 0.0);
  CHECK(own.refine.split.range_deg == 45.0);
}

TEST_CASE("every section of a full session is read") {
  const Session s = Parse(
      "calibration = \"c.txt\"\ncalibration_format = \"qca\"\nframes = \"2:10\"\nfps = 30\nfields = \"bottom\"\n"
      "[[camera]]\nname = \"a\"\ninput = \"a.mp4\"\nbackground = \"bg/a.png\"\n"
      "[[camera]]\nname = \"b\"\ninput = \"b/%d.png\"\nfirst_index = 5\nbackground = \"bg/b.png\"\n"
      "[initial]\npose = \"start.csv\"\nframe = 3\n"
      "[lighting]\nambient = 0.3\n[[lighting.light]]\nposition = [1, 2, 3]\ndirection = [0, 0, -2]\n"
      "cone_half_angle = 40\npenumbra = 5\nintensity = 0.8\n"
      "[score]\nrgb = 2\nnorm = 0.5\nuncovered_cost = 0.1\n"
      "[prediction]\nspace = \"rotations\"\nmax_change_m = 0.05\nmax_change_deg = 8\nhold = [\"l_hip\", \"neck_rotation\"]\n"
      "[track]\nmax_evaluations = 99\n"
      "[output]\nfolder = \"/tmp/o\"\nimages = \"0:3\"\nmontage = false\nmontage_scale = 0.25\nsensitivity = false\n");
  CHECK(s.calibration_format == camera::CalibFormat::kQualisys);
  CHECK(s.frames == "2:10");
  CHECK(s.fps == 30.0);
  CHECK(s.fields == io::FieldOrder::kBottomFirst);
  CHECK(s.cameras[1].first_index == 5);
  CHECK(s.cameras[1].background == "/data/s/bg/b.png");
  CHECK(s.initial.pose_csv == "/data/s/start.csv");
  CHECK(s.initial.frame == 3);
  CHECK(s.lighting.ambient == 0.3);
  REQUIRE(s.lighting.lights.size() == 1);
  CHECK(s.lighting.lights[0].direction_world == glm::dvec3(0, 0, -1));
  CHECK(s.lighting.lights[0].cone_half_angle_deg == 40);
  CHECK(s.lighting.lights[0].penumbra_deg == 5);
  CHECK(s.lighting.lights[0].intensity == 0.8);
  CHECK_FALSE(s.default_lights);
  CHECK(s.score.weights.rgb == 2);
  CHECK(s.score.weights.background);  // every camera has a background
  CHECK(s.score.uncovered_cost == 0.1);
  CHECK(s.schedule.max_evaluations == 99);
  CHECK(s.prediction.space == PredictionSpace::kRotations);
  CHECK(s.prediction.max_change_m == 0.05);
  CHECK(s.prediction.max_change_deg == 8);
  const int l_hip = body::FindDof(s.model, "l_hip_flexion");
  CHECK(s.prediction.hold == std::vector<int>{l_hip, l_hip + 1, l_hip + 2, body::FindDof(s.model, "neck_rotation")});
  CHECK(s.output.folder == "/tmp/o");
  CHECK(s.output.images == "0:3");
  CHECK_FALSE(s.output.montage);
  CHECK(s.output.montage_scale == 0.25);
  CHECK_FALSE(s.output.sensitivity);
}

TEST_CASE("session errors are one line naming the file and the key") {
  using Catch::Matchers::Contains;
  CHECK_THAT(ParseError("calibration = \"c.toml\"\n"), Contains("session.toml: camera: at least one"));
  CHECK_THAT(ParseError("[[camera]]\ninput = \"x\"\n"), Contains("session.toml: calibration: required"));
  CHECK_THAT(ParseError(std::string("calibraton = 1\n") + kMinimal), Contains("session.toml: calibraton: unknown key"));
  CHECK_THAT(ParseError(kMinimal + "[score]\nrbg = 1\n"), Contains("session.toml: score.rbg: unknown key"));
  CHECK_THAT(ParseError(kMinimal + "[output]\nfolder = 3\n"), Contains("output.folder: expected a string"));
  CHECK_THAT(ParseError(kMinimal + "[output]\nsensitivity = 1\n"), Contains("output.sensitivity"));
  {  // [refine]: given, and the default first round of a one-round schedule
    const Session r = Parse(kMinimal + "[refine]\npasses = 3\nfirst_round = 0\nsmoothness = 0.25\n");
    CHECK(r.refine.passes == 3);
    CHECK(r.refine.smoothness == std::vector<double>{0.25});
    CHECK(Parse(kMinimal + "[refine]\nsmoothness = [0, 0.03]\n").refine.smoothness == std::vector<double>{0.0, 0.03});
    CHECK(r.refine.first_round == 0);
    CHECK(Parse(kMinimal + "[refine]\nsweeps = 3\n").refine.sweeps == 3);
    CHECK(Parse(kMinimal).refine.repeats == 2);
    CHECK_FALSE(Parse(kMinimal + "[refine]\nextrapolate_ends = false\n").refine.extrapolate_ends);
    CHECK_FALSE(Parse(kMinimal + "[refine]\ncubic_starts = false\n").refine.cubic_starts);
    CHECK(Parse(kMinimal + "[refine]\nrepeats = 1\n").refine.repeats == 1);
    CHECK(Parse(kMinimal + "[[track.round]]\nlevel = 0\n").refine.first_round == 0);
  }
  CHECK_THAT(ParseError(kMinimal + "[refine]\npasses = -1\n"), Contains("refine.passes: must be >= 0"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\nsmoothness = -1\n"), Contains("refine.smoothness: values must be"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\nsmoothness = []\n"), Contains("refine.smoothness: expected a number"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\nsmoothness = [0, \"a\"]\n"), Contains("refine.smoothness: expected"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\nfirst_round = 3\n"), Contains("refine.first_round: must be a round"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\npass = 1\n"), Contains("refine.pass"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\nsweeps = -1\n"), Contains("refine.sweeps: must be >= 0"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\nsweeps = true\n"), Contains("refine.sweeps"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\nextrapolate_ends = 1\n"), Contains("session.toml: refine.extrapolate_ends"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\ncubic_starts = \"yes\"\n"), Contains("session.toml: refine.cubic_starts"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\nsplit = 3\n"), Contains("session.toml: refine.split: must be a table"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\nrepeats = 0\n"), Contains("session.toml: refine.repeats: must be >= 1"));
  CHECK(Parse(kMinimal).refine.root_search.generations == 80);
  CHECK(Parse(kMinimal + "[refine.root_search]\ngenerations = 0\n").refine.root_search.generations == 0);
  CHECK(Parse(kMinimal + "[refine.root_search]\npopulation = 16\nsigma = 0.25\n").refine.root_search.sigma == 0.25);
  CHECK_THAT(ParseError(kMinimal + "[refine.root_search]\npopulation = 3\n"),
             Contains("session.toml: refine.root_search.population: must be >= 4"));
  CHECK_THAT(ParseError(kMinimal + "[refine.root_search]\ngenerations = -1\n"),
             Contains("refine.root_search.generations: must be >= 0"));
  CHECK_THAT(ParseError(kMinimal + "[refine.root_search]\nunit_m = 0\n"), Contains("refine.root_search.unit_m"));
  CHECK_THAT(ParseError(kMinimal + "[refine.root_search]\nsteps = 3\n"),
             Contains("refine.root_search.steps: unknown key"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\nroot_search = 3\n"), Contains("refine.root_search: must be a table"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\nrepeats = 1.5\n"), Contains("refine.repeats"));
  CHECK_THAT(ParseError(kMinimal + "[refine.split]\nturns = [\"l_elbow_twist\"]\n"),
             Contains("refine.split.turns[0]: not a joint angle of the model: 'l_elbow_twist'"));
  CHECK_THAT(ParseError(kMinimal + "[refine.split]\nturns = [\"root_twist\"]\n"), Contains("refine.split.turns[0]"));
  CHECK_THAT(ParseError(kMinimal + "[refine.split]\nzero = [\"l_elbow_abduction\"]\n"),
             Contains("refine.split.zero: must be a table"));
  CHECK_THAT(ParseError(kMinimal + "[refine.split]\nzero = { l_elbow_abduction = 0 }\n"),
             Contains("refine.split.zero.l_elbow_abduction: must be > 0"));
  CHECK_THAT(ParseError(kMinimal + "[refine.split]\nzero = { nose = 1 }\n"),
             Contains("refine.split.zero.nose: not a joint angle"));
  CHECK_THAT(ParseError(kMinimal + "[refine.split]\ntolerance = -1\n"), Contains("refine.split.tolerance: must be >= 0"));
  CHECK_THAT(ParseError(kMinimal + "[refine.split]\nrange_deg = 200\n"), Contains("refine.split.range_deg: must be <= 180"));
  CHECK_THAT(ParseError(kMinimal + "[refine.split]\nrange = 20\n"), Contains("refine.split.range: unknown key"));
  CHECK_THAT(ParseError(std::string("fps = \"fast\"\n") + kMinimal), Contains("session.toml: fps: expected a number"));
  CHECK_THAT(ParseError(std::string("fps = -1\n") + kMinimal), Contains("fps: must be 0.001 .. 1e6 frames per second"));
  // A frame range is text, or a frame number for one frame.
  CHECK(Parse(std::string("frames = 2\n") + kMinimal).frames == "2");
  CHECK(Parse(kMinimal + "[output]\nimages = 3\n").output.images == "3");
  CHECK_THAT(ParseError(std::string("frames = 2.5\n") + kMinimal),
             Contains("session.toml: frames: expected a frame range (\"A:B\", \"A:\", \":B\") or a frame number"));
  CHECK_THAT(ParseError(std::string("fps = 1e308\n") + kMinimal), Contains("fps: must be 0.001 .. 1e6"));
  CHECK_THAT(ParseError(std::string("fields = \"left\"\n") + kMinimal), Contains("fields: must be \"top\" or \"bottom\""));
  CHECK_THAT(ParseError(std::string("calibration_format = \"xml\"\n") + kMinimal), Contains("calibration_format"));
  CHECK_THAT(ParseError(std::string("initial = 3\n") + kMinimal), Contains("initial: expected a table"));
  CHECK_THAT(ParseError(kMinimal + "[[camera]]\ninput = \"c\"\nbogus = 1\n"),
             Contains("session.toml: camera[2].bogus: unknown key"));
  CHECK_THAT(ParseError(kMinimal + "[[camera]]\nname = \"c\"\n"), Contains("camera[2].input: required"));
  CHECK_THAT(ParseError(kMinimal + "[lighting]\n[[lighting.light]]\nintensity = 1\n"),
             Contains("lighting.light[0].position: required"));
  CHECK_THAT(ParseError(kMinimal + "[lighting]\n[[lighting.light]]\nposition = [1, 2]\n"),
             Contains("lighting.light[0].position: expected an array of 3 numbers"));
  CHECK_THAT(ParseError(kMinimal + "[lighting]\n[[lighting.light]]\nposition = [1, 2, 3]\ncone_half_angle = 30\n"
                                   "penumbra = 40\n"),
             Contains("session.toml: lighting.light[0].penumbra: must not exceed cone_half_angle (30 degrees)"));
  // An empty file name is not taken for "absent" (or for the session's folder).
  CHECK_THAT(ParseError(kMinimal + "[[camera]]\ninput = \"c\"\ndigitised = \"\"\n"),
             Contains("session.toml: camera[2].digitised: must not be empty"));
  CHECK_THAT(ParseError(kMinimal + "[[camera]]\ninput = \"c\"\nbackground = \"\"\n"),
             Contains("session.toml: camera[2].background: must not be empty"));
  CHECK_THAT(ParseError(kMinimal + "[initial]\npose = \"\"\n"), Contains("session.toml: initial.pose: must not be empty"));
  CHECK_THAT(ParseError(kMinimal + "[output]\nfolder = \"\"\n"), Contains("session.toml: output.folder: must not be empty"));
  CHECK_THAT(ParseError(kMinimal + "[output]\nimages = \"\"\n"), Contains("session.toml: output.images: must not be empty"));
  CHECK_THAT(ParseError(std::string("model = \"\"\n") + kMinimal), Contains("session.toml: model: must not be empty"));
  {
    std::string nine = kMinimal + "[lighting]\n";
    for (int i = 0; i < 9; ++i) nine += "[[lighting.light]]\nposition = [1, 2, 3]\n";
    CHECK_THAT(ParseError(nine), Contains("session.toml: lighting.light: 9 lights; the engine draws at most 8"));
  }
  CHECK_THAT(ParseError(kMinimal + "[score]\nbackground = true\n"),
             Contains("score.background: true needs a background for every camera"));
  CHECK_THAT(ParseError(kMinimal + "[track]\nfixed = [\"l_shoulda\"]\n"), Contains("track.fixed"));
  CHECK_THAT(ParseError(std::string("model = \"nope.toml\"\n") + kMinimal), Contains("session.toml: model: no such file"));
  CHECK_THAT(ParseError(kMinimal + "[output]\nmontage_scale = 2\n"), Contains("output.montage_scale"));
  CHECK_THAT(ParseError(kMinimal + "[prediction]\nmax_change_deg = -1\n"),
             Contains("session.toml: prediction.max_change_deg: must be >= 0"));
  CHECK_THAT(ParseError(kMinimal + "[prediction]\nhold = [\"l_hip_rotation\", \"l_hip_rotaton\"]\n"),
             Contains("session.toml: prediction.hold[1]: unknown DoF or joint 'l_hip_rotaton'"));
  CHECK_THAT(ParseError(kMinimal + "[prediction]\nspace = \"euler\"\n"),
             Contains("session.toml: prediction.space: must be \"rotations\" or \"angles\""));
  CHECK_THAT(ParseError("calibration = \"c\"\n[[camera]\n"), Contains("session.toml: line 2"));
  // Too few digitised views (and no pose CSV).
  CHECK_THAT(ParseError("calibration = \"c.toml\"\n[[camera]]\ninput = \"a\"\ndigitised = \"d.csv\"\n"
                        "[[camera]]\ninput = \"b\"\n"),
             Contains("session.toml: initial.pose: no initial pose: give initial.pose or camera.digitised for >= 2 "
                      "views (have 1)"));
  CHECK_THAT(ParseError(kMinimal + "[initial]\nframe = 2\n"), Contains("initial.frame: needs initial.pose"));
  // Every message is one line.
  CHECK(ParseError(std::string("x = 1\n") + kMinimal).find('\n') == std::string::npos);
}

TEST_CASE("session numbers must be finite: nan and inf are refused for every key") {
  using Catch::Matchers::Contains;
  CHECK_THAT(ParseError(std::string("fps = inf\n") + kMinimal), Contains("session.toml: fps: must be a finite number, not inf"));
  CHECK_THAT(ParseError(std::string("fps = nan\n") + kMinimal), Contains("fps: must be a finite number, not nan"));
  CHECK_THAT(ParseError(kMinimal + "[score]\nrgb = inf\n"), Contains("session.toml: score.rgb: must be a finite number"));
  CHECK_THAT(ParseError(kMinimal + "[prediction]\nmax_change_deg = inf\n"), Contains("prediction.max_change_deg: must be a finite"));
  CHECK_THAT(ParseError(kMinimal + "[lighting]\nambient = -inf\n"), Contains("lighting.ambient: must be a finite number"));
  CHECK_THAT(ParseError(kMinimal + "[lighting]\n[[lighting.light]]\nposition = [nan, -3, 4.4]\n"),
             Contains("lighting.light[0].position: must hold 3 finite numbers"));
  CHECK_THAT(ParseError(kMinimal + "[[track.stage]]\ndofs = [\"root\"]\nstep_m = inf\n"),
             Contains("track.stage[0].step_m: must be a finite number"));
  CHECK_THAT(ParseError(kMinimal + "[refine]\nsmoothness = [0, inf]\n"), Contains("refine.smoothness: must hold finite numbers"));
  CHECK(Parse(kMinimal + "[score]\nrgb = 2.5\n").score.weights.rgb == 2.5);  // finite numbers still pass
  CHECK_THAT(ParseError(kMinimal + "[score]\nrgb = 1e308\n"), Contains("session.toml: score.rgb: must be <= 1000"));
  CHECK_THAT(ParseError(kMinimal + "[score]\nnorm = 1001\n"), Contains("session.toml: score.norm: must be <= 1000"));
  CHECK(Parse(kMinimal + "[score]\nrgb = 1000\n").score.weights.rgb == 1000.0);
  CHECK_THAT(ParseError(kMinimal + "[score]\nuncovered_cost = 5.5\n"),
             Contains("session.toml: score.uncovered_cost: must be <= 3 rgb + 2 norm (5)"));
  CHECK(Parse(kMinimal + "[score]\nuncovered_cost = 5\n").score.uncovered_cost == 5.0);
  CHECK(Parse(kMinimal + "[score]\nrgb = 0.1\nnorm = 0\n").score.uncovered_cost == 0.5);  // the default: not checked
  CHECK_THAT(ParseError(kMinimal + "[score]\nrgb = 0\nnorm = 0\n"),
             Contains("session.toml: score.rgb: rgb and norm are both 0: the score would compare nothing"));
  CHECK(Parse(kMinimal + "[score]\nrgb = 0\n").score.weights.rgb == 0.0);  // one of them is enough
}

TEST_CASE("a camera name is used once: it picks the calibration's camera") {
  using Catch::Matchers::Contains;
  CHECK_THAT(ParseError("calibration = \"c.toml\"\n[[camera]]\nname = \"front\"\ninput = \"a\"\ndigitised = \"d1.csv\"\n"
                        "[[camera]]\nname = \"front\"\ninput = \"b\"\ndigitised = \"d2.csv\"\n"),
             Contains("session.toml: camera[1].name: camera 'front' is already camera[0]"));
  CHECK(ParseError("calibration = \"c.toml\"\n[[camera]]\nname = \"front\"\ninput = \"a\"\ndigitised = \"d1.csv\"\n"
                   "[[camera]]\nname = \"side\"\ninput = \"b\"\ndigitised = \"d2.csv\"\n")
            .empty());
}

TEST_CASE("a folder given as the session file is named as such") {
  test_support::TempDir dir;
  CHECK_THROWS_WITH(LoadSession(dir.path(), kDefaultModel), dir.path() + ": is a folder, not a session file (TOML)");
}

TEST_CASE("a missing session file is an error naming it") {
  CHECK_THROWS_WITH(LoadSession("/no/such/session.toml", kDefaultModel),
                    Catch::Matchers::Contains("/no/such/session.toml: cannot read the session file"));
}

TEST_CASE("inputs: cameras by name or position, count mismatch and size checks") {
  using Catch::Matchers::Contains;
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(dir.path(), {.frames = 1});
  SECTION("the fixture opens: views, backgrounds, rate, initial pose") {
    const Session s = LoadSession(path, kDefaultModel);
    SessionInputs in(s);
    CHECK(in.num_views() == 3);
    CHECK(in.cameras()[1].name == "side");
    CHECK(in.backgrounds().size() == 3);
    CHECK(in.frame_count() == 1);
    CHECK(in.rate() == 25.0);
    CHECK(in.warnings().empty());
    CHECK(in.ReadFrame(0)[2].size() == cv::Size(96, 72));
    CHECK(InitialPose(s, in.cameras()).dof == body::Pose{io::ReadPoseCsv(dir.File("start.csv")).rows[0].dof}.dof);
  }
  SECTION("two unnamed inputs for a three-camera calibration") {
    testing::WriteText(path, "calibration = \"Calib.toml\"\n[initial]\npose = \"start.csv\"\n"
                             "[[camera]]\ninput = \"front/%04d.png\"\n[[camera]]\ninput = \"side/%04d.png\"\n");
    CHECK_THROWS_WITH(SessionInputs(LoadSession(path, kDefaultModel)),
                      Contains("session.toml: camera: 2 [[camera]] inputs but") && Contains("has 3 cameras"));
  }
  SECTION("a DLT CSV calibration: sizes from the inputs, cameras by position") {
    camera::WriteCalibration(dir.File("calib.csv"), camera::CalibFormat::kDltCsv,
                             camera::ReadCalibToml(dir.File("Calib.toml")));
    std::string text = testing::ReadFile(path);
    text.replace(text.find("Calib.toml"), 10, "calib.csv");
    for (const std::string& name : testing::CameraNames()) text.erase(text.find("name = \"" + name + "\"\n"), 10 + name.size());
    testing::WriteText(path, text);
    SessionInputs in(LoadSession(path, kDefaultModel));
    REQUIRE(in.num_views() == 3);
    const camera::CameraSet truth = camera::ReadCalibToml(dir.File("Calib.toml"));
    CHECK(in.views()[2].fx == Approx(truth[2].fx).epsilon(1e-6));
    CHECK(in.views()[2].cam_from_world.translation.z == Approx(truth[2].cam_from_world.translation.z).epsilon(1e-6));
  }
  SECTION("a calibration of unknown format") {
    std::string text = testing::ReadFile(path);
    text.replace(text.find("Calib.toml"), 10, "Calib.txt");
    testing::WriteText(path, text);
    CHECK_THROWS_WITH(SessionInputs(LoadSession(path, kDefaultModel)),
                      Contains("session.toml: calibration: cannot tell the format") && Contains("calibration_format"));
  }
  SECTION("an unknown camera name") {
    testing::WriteText(path, "calibration = \"Calib.toml\"\n[initial]\npose = \"start.csv\"\n"
                             "[[camera]]\nname = \"back\"\ninput = \"front/%04d.png\"\n");
    CHECK_THROWS_WITH(SessionInputs(LoadSession(path, kDefaultModel)),
                      Contains("camera[0].name: no camera 'back'"));
  }
  SECTION("frames smaller than their background and calibration: the frames are named") {
    io::WritePng(dir.File("front/0000.png"), cv::Mat(64, 96, CV_8UC3, cv::Scalar(10, 20, 30)));
    CHECK_THROWS_WITH(SessionInputs(LoadSession(path, kDefaultModel)),
                      Contains("front/%04d.png: frame 0: size 96x64 differs from the background's and the "
                               "calibration's 96x72"));
  }
  SECTION("frames a little smaller than the calibration (codec padding) are accepted with a warning") {
    camera::CameraSet cams = camera::ReadCalibToml(dir.File("Calib.toml"));
    cams[0].height += 8;
    camera::WriteCalibToml(dir.File("Calib.toml"), cams);
    SessionInputs in(LoadSession(path, kDefaultModel));
    REQUIRE(in.warnings().size() == 1);
    CHECK_THAT(in.warnings()[0], Contains("96x72 but the calibration is for 96x80"));
    CHECK(in.views()[0].height == 72);
    CHECK(in.views()[0].cy == cams[0].cy);
  }
  SECTION("a radial distortion that folds the image is accepted with a warning naming the camera") {
    camera::CameraSet cams = camera::ReadCalibToml(dir.File("Calib.toml"));
    cams[1].distortion[0] = -50.0;  // r (1 + k1 r^2) turns back well inside the image
    camera::WriteCalibToml(dir.File("Calib.toml"), cams);
    SessionInputs in(LoadSession(path, kDefaultModel));
    REQUIRE(in.warnings().size() == 1);
    CHECK_THAT(in.warnings()[0], Contains("Calib.toml: side.distortions: the radial distortion folds the image"));
  }
  SECTION("other size mismatches are refused") {
    camera::CameraSet cams = camera::ReadCalibToml(dir.File("Calib.toml"));
    cams[1].width -= 2;
    camera::WriteCalibToml(dir.File("Calib.toml"), cams);
    CHECK_THROWS_WITH(SessionInputs(LoadSession(path, kDefaultModel)),
                      Contains("camera side: images are 96x72 but the calibration is for 94x72"));
  }
}

TEST_CASE("inputs: interlaced fields double the frames and the rate") {
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(dir.path(), {.frames = 1, .top = "fields = \"bottom\"\nfps = 25\n"});
  SessionInputs in(LoadSession(path, kDefaultModel));
  CHECK(in.frame_count() == 2);
  CHECK(in.rate() == 50.0);
  const std::vector<cv::Mat> later = in.ReadFrame(1);
  const cv::Mat frame = io::ReadImageRgb8(dir.File("front/0000.png"));
  // The later field (bottom first: the top field) keeps the frame's even rows.
  CHECK(cv::norm(later[0].row(2), frame.row(2), cv::NORM_INF) == 0);
}

TEST_CASE("the initial pose: limits, rows, and digitised joint centres fitted by IK") {
  using Catch::Matchers::Contains;
  test_support::TempDir dir;
  const std::string path = testing::WriteSessionFixture(dir.path(), {.frames = 1});
  const body::BodyModel& model = testing::AdultModel();
  Session s = LoadSession(path, kDefaultModel);
  const camera::CameraSet cams = SessionInputs(s).cameras();
  SECTION("outside the limits") {
    body::Pose bad = testing::PerturbedStart(model);
    bad.dof[static_cast<std::size_t>(body::FindDof(model, "l_knee_flexion"))] = 400.0;
    io::PoseCsvWriter(dir.File("start.csv"), body::DofNames(model)).Write(0, 0.0, bad.dof, 0.0);
    CHECK_THROWS_WITH(InitialPose(s, cams), Contains("session.toml: initial: initial pose outside the limits") &&
                                                Contains("l_knee_flexion"));
  }
  SECTION("a frame the CSV lacks") {
    s.initial.frame = 7;
    CHECK_THROWS_WITH(InitialPose(s, cams), Contains("initial.frame: no row for frame 7"));
  }
  SECTION("digitised points seen in fewer than two views") {
    s.initial.pose_csv.clear();
    s.cameras[0].digitised = dir.File("d0.csv");
    s.cameras[1].digitised = dir.File("d1.csv");
    camera::WriteImagePoints(s.cameras[0].digitised, {{"l_hip", {10, 20}}, {"r_hip", {30, 20}}});
    camera::WriteImagePoints(s.cameras[1].digitised, {{"l_knee", {10, 20}}});
    CHECK_THROWS_WITH(InitialPose(s, cams), Contains("camera.digitised: only 0 joint centres are seen in >= 2 views"));
  }
  SECTION("an unknown joint centre in a digitised file names that file") {
    s.initial.pose_csv.clear();
    s.cameras[0].digitised = dir.File("d0.csv");
    s.cameras[1].digitised = dir.File("d1.csv");
    camera::WriteImagePoints(s.cameras[0].digitised, {{"l_hip", {10, 20}}, {"r_hip", {30, 20}}});
    camera::WriteImagePoints(s.cameras[1].digitised, {{"l_hip", {10, 20}}, {"rooot", {20, 20}}});
    CHECK_THROWS_WITH(InitialPose(s, cams), Contains(dir.File("d1.csv") + ": rooot: unknown joint centre (the model's: "));
  }
  SECTION("a digitised point outside its camera's image") {
    s.initial.pose_csv.clear();
    s.cameras[0].digitised = dir.File("d0.csv");
    s.cameras[1].digitised = dir.File("d1.csv");
    camera::WriteImagePoints(s.cameras[0].digitised, {{"l_hip", {10, 20}}, {"r_hip", {30, 20}}});
    camera::WriteImagePoints(s.cameras[1].digitised, {{"l_hip", {10, 20}}, {"r_hip", {cams[1].width + 5.0, 20}}});
    CHECK_THROWS_WITH(InitialPose(s, cams), Contains(dir.File("d1.csv") + ": r_hip: point at (") &&
                                                Contains("is outside the " + std::to_string(cams[1].width) + "x"));
  }
  SECTION("digitised in three views") {
    const body::Pose truth = testing::TruePose(model, 0);
    const std::vector<glm::dvec3> points = body::JointCentres(model, truth);
    const std::vector<std::string> names = body::PointNames(model);
    s.initial.pose_csv.clear();
    for (std::size_t v = 0; v < 3; ++v) {
      std::vector<camera::ImagePoint> image;
      for (std::size_t i = 0; i < names.size(); ++i)
        if (const auto uv = camera::Project(cams[v], points[i])) image.push_back({names[i], {uv->x, uv->y}});
      s.cameras[v].digitised = dir.File(std::string("d").append(std::to_string(v)).append(".csv"));
      camera::WriteImagePoints(s.cameras[v].digitised, image);
    }
    std::vector<std::string> warnings;
    const body::Pose pose = InitialPose(s, cams, &warnings);
    CHECK(warnings.empty());
    const std::vector<glm::dvec3> fitted = body::JointCentres(model, pose);
    double worst = 0;
    for (std::size_t i = 0; i < points.size(); ++i) worst = std::max(worst, glm::length(fitted[i] - points[i]));
    CHECK(worst < 1e-3);  // metres
  }
  SECTION("digitised points that disagree: a warning per point, and one for a fit far off") {
    const body::Pose truth = testing::TruePose(model, 0);
    std::vector<glm::dvec3> points = body::JointCentres(model, truth);
    const std::vector<std::string> names = body::PointNames(model);
    auto at = [&](const std::string& n) {
      return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
    };
    points[at("l_hand_tip")] += glm::dvec3(0.0, 0.0, 0.6);  // seen alike in every view, 0.6 m from the hand
    s.initial.pose_csv.clear();
    for (std::size_t v = 0; v < 3; ++v) {
      std::vector<camera::ImagePoint> image;
      for (std::size_t i = 0; i < names.size(); ++i) {
        // Camera 1 has the labels of the left knee and the top of the head swapped.
        const std::size_t from =
            v != 1 ? i : names[i] == "l_knee" ? at("head_tip") : names[i] == "head_tip" ? at("l_knee") : i;
        if (const auto uv = camera::Project(cams[v], points[from])) image.push_back({names[i], {uv->x, uv->y}});
      }
      s.cameras[v].digitised = dir.File(std::string("d").append(std::to_string(v)).append(".csv"));
      camera::WriteImagePoints(s.cameras[v].digitised, image);
    }
    std::vector<std::string> warnings;
    InitialPose(s, cams, &warnings);
    for (const std::string& w : warnings) UNSCOPED_INFO(w);
    REQUIRE(warnings.size() == 3);
    CHECK_THAT(warnings[0], Contains("session.toml: camera.digitised: head_tip: its 3 views' rays miss each other by"));
    CHECK_THAT(warnings[1], Contains("camera.digitised: l_knee: its 3 views'"));
    CHECK_THAT(warnings[2], Contains("camera.digitised: ") && Contains(": the body's fit is 0.") &&
                                Contains("m from its triangulated position"));
  }
}

}  // namespace
}  // namespace ellitrack::track
