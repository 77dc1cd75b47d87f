#include "synth/synth.h"

#include <algorithm>
#include <cmath>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "body/kinematics.h"
#include "body/model_io.h"
#include "camera/calib_toml.h"
#include "camera/points_csv.h"
#include "core/error.h"
#include "core/folder.h"
#include "io/frame_source.h"
#include "io/image_file.h"
#include "io/result_csv.h"
#include "synth/background.h"
#include "synth/target_render.h"
#include "track/lighting_toml.h"
#include "track/toml_fields.h"

namespace ellitrack::synth {

namespace {

namespace fs = std::filesystem;

std::string FramePath(const std::string& dir, const std::string& camera, int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "%04d.png", frame);
  return (fs::path(dir) / camera / name).string();
}

std::string Number(double v) { return track::ShortestDouble(v); }

void WriteDigitised(const std::string& path, const camera::Camera& cam, const std::vector<std::string>& names,
                    const std::vector<glm::dvec3>& centres, double noise_px, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<camera::ImagePoint> points;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double du = noise_px * noise(rng), dv = noise_px * noise(rng);  // drawn for every point: stable seeds
    const std::optional<glm::dvec2> uv = camera::ProjectSeen(cam, centres[i]);
    if (!uv) continue;
    const cv::Point2d p(uv->x + du, uv->y + dv);
    if (p.x < -0.5 || p.y < -0.5 || p.x > cam.width - 0.5 || p.y > cam.height - 0.5) continue;
    points.push_back({names[i], p});
  }
  camera::WriteImagePoints(path, points);
}

void WriteSession(const std::string& path, const Scene& scene, double fps, int frames) {
  std::ostringstream t;
  t << "# Written by `ellitrack synth` from " << scene.file << ": track it with `ellitrack track " << path << "`.\n"
    << "# The truth is truth.csv / joints.csv next to this file.\n"
    << "calibration = \"Calib.toml\"\n"
    << "model = \"model.toml\"\n"
    << "frames = \"0:" << frames << "\"\n"
    << "fps = " << Number(fps) << "\n";
  for (const SceneCamera& c : scene.cameras)
    t << "\n[[camera]]\n"
      << "name = \"" << c.name << "\"\n"
      << "input = \"" << c.name << "/%04d.png\"\n"
      << "background = \"background/" << c.name << ".png\"\n"
      << "digitised = \"digitised/" << c.name << ".csv\"\n";
  t << "\n" << track::FormatLightingToml(scene.lighting) << "\n[score]\nbackground = true\n"
    << "\n[output]\nfolder = \"track\"\n";
  std::ofstream out(path, std::ios::binary);
  out << t.str();
  out.close();
  if (!out) throw InputError(path, "", "cannot write file");
}

}  // namespace

SynthResult WriteSynthSequence(const Scene& scene, const body::BodyModel& model, const Motion& motion,
                               const SynthOptions& options, const std::function<void(int, int)>& progress) {
  if (options.out_dir.empty()) throw InvalidArgument("synth: no output folder");
  if (!(options.digitise_noise_px >= 0) || !std::isfinite(options.digitise_noise_px))
    throw InvalidArgument("synth: --digitise-noise must be >= 0");
  io::FrameRange range;
  try {
    range = io::ParseFrameRange(options.frames, static_cast<int>(motion.poses.size()));
  } catch (const Error& e) {
    throw InputError(motion.file, "--frames", e.what());
  }
  const std::string& dir = options.out_dir;
  const camera::CameraSet cameras = SceneCameras(scene);
  try {  // before any folder is made: the scene (and --scale) is at fault, not a file yet to be written
    camera::ValidateSet(cameras, "Calib.toml");
  } catch (const InputError& e) {
    throw InputError(scene.file, "camera", std::string("makes an unusable calibration (") + e.what() + ")");
  }
  // The tracker's coarsest pyramid level is a quarter of the image.
  for (std::size_t i = 0; i < cameras.size(); ++i)
    if (cameras[i].width < 16 || cameras[i].height < 16)
      throw InputError(scene.file, "camera[" + std::to_string(i) + "] (" + cameras[i].name + ")",
                       std::to_string(cameras[i].width) + "x" + std::to_string(cameras[i].height) +
                           " pixels (after --scale): at least 16x16 needed");
  // A camera that sees none of the first frame's joint centres would get an
  // empty digitised file, which the session it writes cannot start from.
  const std::vector<glm::dvec3> first = body::JointCentres(model, motion.poses[static_cast<std::size_t>(range.begin)]);
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const camera::Camera& cam = cameras[i];
    const bool sees_one = std::any_of(first.begin(), first.end(), [&](const glm::dvec3& x) {
      const std::optional<glm::dvec2> uv = camera::ProjectSeen(cam, x);
      return uv && uv->x >= -0.5 && uv->y >= -0.5 && uv->x <= cam.width - 0.5 && uv->y <= cam.height - 0.5;
    });
    if (!sees_one)
      throw InputError(scene.file, "camera[" + std::to_string(i) + "] (" + cam.name + ")",
                       "sees none of the body's joint centres in the first frame (motion row " +
                           std::to_string(range.begin) + "): aim it at the body");
  }
  RefuseIfPresent(dir, "summary.json", "--out",
                  "the folder holds a track's results, which the synthetic sequence would mix with: synthesise into "
                  "another folder");
  const std::vector<engine::View> views = SceneViews(scene);
  std::vector<std::string> folders = {"background", "digitised"};
  for (const SceneCamera& c : scene.cameras) folders.push_back(c.name);
  for (const std::string& sub : folders) CreateFolder((fs::path(dir) / sub).string(), "output folder");

  // A lens with distortion records each pixel along its own ray: the
  // renderer casts those (the tracker undistorts the images back to the
  // pinholes of `views`).
  std::vector<cv::Mat> rays(cameras.size());
  for (std::size_t i = 0; i < cameras.size(); ++i)
    if (cameras[i].HasDistortion()) rays[i] = camera::NormalisedCoordinateMap(cameras[i]);
  const TargetBody target = MakeTargetBody(model, options.body);
  const std::vector<std::string> dof_names = body::DofNames(model), point_names = body::PointNames(model);
  const double fps = motion.fps;

  camera::WriteCalibToml((fs::path(dir) / "Calib.toml").string(), cameras);
  body::SaveModel(model, (fs::path(dir) / "model.toml").string());
  std::vector<cv::Mat> backgrounds;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const std::uint32_t cam = static_cast<std::uint32_t>(i);
    backgrounds.push_back(BackgroundImage(scene.background, cameras[i].width, cameras[i].height, cam));
    // The empty scene as a camera would record it: its own noise (frame seed ~0).
    io::WritePng((fs::path(dir) / "background" / (cameras[i].name + ".png")).string(),
                 ApplySensor(backgrounds[i], options.sensor, MixSeed(options.seed, 0xFFFFFFFFu, cam)));
  }
  for (std::size_t i = 0; i < cameras.size(); ++i)
    WriteDigitised((fs::path(dir) / "digitised" / (cameras[i].name + ".csv")).string(), cameras[i], point_names,
                   first, options.digitise_noise_px, MixSeed(options.seed, 0xFFFFFFFEu, static_cast<std::uint32_t>(i)));
  const std::string session = (fs::path(dir) / "session.toml").string();
  WriteSession(session, scene, fps, range.count());

  io::PoseCsvWriter truth((fs::path(dir) / "truth.csv").string(), dof_names);
  io::JointsCsvWriter joints((fs::path(dir) / "joints.csv").string(), point_names);
  for (int k = 0; k < range.count(); ++k) {
    const body::Pose& pose = motion.poses[static_cast<std::size_t>(range.begin + k)];
    const std::vector<Capsule> capsules = PoseCapsules(model, target, pose);
    for (std::size_t i = 0; i < views.size(); ++i) {
      const cv::Mat clean = RenderTarget(capsules, views[i], scene.lighting, backgrounds[i], nullptr, rays[i]);
      io::WritePng(FramePath(dir, cameras[i].name, k),
                   ApplySensor(clean, options.sensor,
                               MixSeed(options.seed, static_cast<std::uint32_t>(range.begin + k), static_cast<std::uint32_t>(i))));
    }
    const double time = k / fps;
    truth.Write(k, time, pose.dof, 0.0);
    joints.Write(k, time, body::JointCentres(model, pose));
    if (progress) progress(k + 1, range.count());
  }
  return {range.count(), fps, session};
}

}  // namespace ellitrack::synth
