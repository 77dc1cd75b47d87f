#include "track/session_inputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <opencv2/imgproc.hpp>

#include "body/ik.h"
#include "body/kinematics.h"
#include "camera/calibration_io.h"
#include "camera/points_csv.h"
#include "camera/triangulate.h"
#include "core/error.h"
#include "io/fields.h"
#include "io/image_file.h"
#include "io/result_csv.h"
#include "track/toml_fields.h"

namespace ellitrack::track {

namespace {

std::unique_ptr<io::FrameSource> OpenSource(const Session& s, const SessionCamera& c) {
  io::SourceOptions options;
  options.first_index = c.first_index;
  std::unique_ptr<io::FrameSource> source = io::OpenFrameSource(c.input, options);
  if (s.fields) source = std::make_unique<io::FieldSource>(std::move(source), *s.fields);
  return source;
}

// Accepts a frame smaller than the calibration by < kMaxPaddingPx on the
// right / bottom (same principal point: the camera just loses those
// rows / columns) with a warning; other mismatches throw io's message.
camera::Camera FitToFrames(camera::Camera cam, const io::FrameSource& source, std::vector<std::string>& warnings) {
  const cv::Size frame = source.size();
  const int dw = cam.width - frame.width, dh = cam.height - frame.height;
  if (dw == 0 && dh == 0) return cam;
  if (dw < 0 || dh < 0 || dw >= kMaxPaddingPx || dh >= kMaxPaddingPx)
    io::CheckCalibrationSize(source, cam.name, cam.width, cam.height);
  warnings.push_back(source.name() + ": camera " + cam.name + ": images are " + io::SizeText(frame) +
                     " but the calibration is for " + io::SizeText({cam.width, cam.height}) +
                     " (codec padding?): using the calibration cropped to the images");
  cam.width = frame.width;
  cam.height = frame.height;
  return cam;
}

engine::View ViewOf(const camera::Camera& distorted) {
  const camera::Camera c = camera::UndistortedPinhole(distorted);
  engine::View v;
  v.fx = c.fx, v.fy = c.fy, v.cx = c.cx, v.cy = c.cy;
  v.width = c.width, v.height = c.height;
  v.cam_from_world = c.cam_from_world;
  return v;
}

// Calibration camera of every session camera, by name or by position.
camera::CameraSet MatchCameras(const Session& s, const camera::CameraSet& calib) {
  bool named = false;
  for (const SessionCamera& c : s.cameras) named = named || !c.name.empty();
  if (!named && calib.size() != s.cameras.size())
    throw InputError(s.file, "camera", std::to_string(s.cameras.size()) + " [[camera]] inputs but " + s.calibration +
                                           " has " + std::to_string(calib.size()) +
                                           " cameras (name them with camera.name to use a subset)");
  camera::CameraSet out;
  for (std::size_t i = 0; i < s.cameras.size(); ++i) {
    const std::string& name = s.cameras[i].name;
    if (!named) {
      out.push_back(calib[i]);
      continue;
    }
    if (name.empty()) throw InputError(s.file, "camera[" + std::to_string(i) + "].name", "name every camera or none");
    const auto it = std::find_if(calib.begin(), calib.end(), [&](const camera::Camera& c) { return c.name == name; });
    if (it == calib.end())
      throw InputError(s.file, "camera[" + std::to_string(i) + "].name",
                       "no camera '" + name + "' in " + s.calibration);
    out.push_back(*it);
  }
  return out;
}

}  // namespace

SessionInputs::SessionInputs(const Session& s) {
  camera::CalibReadOptions read;  // DLT CSV: names (cam1, cam2... when unnamed) and sizes in input order
  for (std::size_t i = 0; i < s.cameras.size(); ++i) {
    sources_.push_back(OpenSource(s, s.cameras[i]));
    read.names.push_back(s.cameras[i].name.empty() ? "cam" + std::to_string(i + 1) : s.cameras[i].name);
    read.sizes.push_back(sources_.back()->size());
  }
  camera::CalibFormat format{};
  try {
    format = s.calibration_format.value_or(camera::FormatFromPath(s.calibration));
  } catch (const InputError&) {
    throw InputError(s.file, "calibration", "cannot tell the format of '" + s.calibration +
                                                "' from its extension: set calibration_format (toml, qca, yaml, dlt)");
  }
  const camera::CameraSet calib = camera::ReadCalibration(s.calibration, format, read);
  const camera::CameraSet matched = MatchCameras(s, calib);
  frame_count_ = sources_[0]->frame_count();
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    const io::FrameSource& src = *sources_[i];
    cameras_.push_back(FitToFrames(matched[i], src, warnings_));
    views_.push_back(ViewOf(cameras_.back()));
    if (!camera::DistortionMonotonic(cameras_.back()))
      warnings_.push_back(s.calibration + ": " + cameras_.back().name +
                          ".distortions: the radial distortion folds the image back on itself before its corners "
                          "(an over-fitted calibration): pixels near the edges are undistorted wrongly");
    cv::Mat mx, my;
    if (cameras_.back().HasDistortion()) {
      camera::UndistortionMaps maps = camera::MakeUndistortionMaps(cameras_.back());
      mx = maps.map_x, my = maps.map_y;
    }
    map_x_.push_back(mx), map_y_.push_back(my);
    if (src.frame_count() != frame_count_)
      warnings_.push_back(src.name() + ": " + std::to_string(src.frame_count()) + " frames, camera 0 has " +
                          std::to_string(frame_count_) + ": using the shorter");
    frame_count_ = std::min(frame_count_, src.frame_count());
  }
  for (std::size_t i = 0; i < s.cameras.size() && !s.cameras[i].background.empty(); ++i) {
    cv::Mat bg = io::ReadImageRgb8(s.cameras[i].background, "background");
    if (bg.size() != sources_[i]->size() && bg.size() == cv::Size(matched[i].width, matched[i].height))
      throw InputError(sources_[i]->name(), "frame 0",  // background and calibration agree: the frames differ
                       "size " + io::SizeText(sources_[i]->size()) + " differs from the background's and the "
                       "calibration's " + io::SizeText(bg.size()));
    if (bg.size() != sources_[i]->size())
      throw InputError(s.cameras[i].background, "background",
                       "size " + io::SizeText(bg.size()) + " differs from the images' " +
                           io::SizeText(sources_[i]->size()));
    if (!map_x_[i].empty()) cv::remap(bg.clone(), bg, map_x_[i], map_y_[i], camera::kUndistortInterpolation, cv::BORDER_CONSTANT);
    backgrounds_.push_back(bg);
  }
  if (backgrounds_.size() != s.cameras.size()) backgrounds_.clear();  // partial: not used (score.background checks)
  const double multiplier = s.fields ? 2.0 : 1.0;
  if (s.fps) rate_ = *s.fps * multiplier;
  else if (sources_[0]->fps() > 0) rate_ = sources_[0]->fps();  // a FieldSource already doubles it
  else rate_ = 25.0 * multiplier;
}

std::vector<cv::Mat> SessionInputs::ReadFrame(int k) {
  std::vector<cv::Mat> out;
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    cv::Mat image = sources_[i]->Read(k);
    if (!map_x_[i].empty()) {
      cv::Mat undistorted;
      cv::remap(image, undistorted, map_x_[i], map_y_[i], camera::kUndistortInterpolation, cv::BORDER_CONSTANT);
      image = undistorted;
    }
    out.push_back(image);
  }
  return out;
}

engine::Lighting SessionLighting(const Session& session, const camera::CameraSet& cameras) {
  engine::Lighting lighting = session.lighting;
  if (!session.default_lights || cameras.empty()) return lighting;
  glm::dvec3 centre(0.0);
  for (const camera::Camera& c : cameras) centre += c.Centre() / static_cast<double>(cameras.size());
  engine::Light light;
  light.position_world = centre;
  light.intensity = 0.75;
  lighting.lights.push_back(light);
  return lighting;
}

namespace {

body::Pose PoseFromCsv(const Session& s) {
  const io::PoseTable table = io::ReadPoseCsv(s.initial.pose_csv);
  io::RequireDofColumns(s.initial.pose_csv, table.dof_names, body::DofNames(s.model));
  for (const io::PoseRow& row : table.rows)
    if (!s.initial.frame || row.frame == *s.initial.frame) return body::Pose{row.dof};
  throw InputError(s.file, s.initial.frame ? "initial.frame" : "initial.pose",
                   s.initial.frame ? "no row for frame " + std::to_string(*s.initial.frame) + " in " + s.initial.pose_csv
                                   : s.initial.pose_csv + " has no rows");
}

// "a, b, c".
std::string CommaList(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Digitised points that disagree this much are worth a warning: their views'
// rays miss each other by more than kMaxDigitisedRmsPx RMS (a careful
// digitiser is within a few pixels), or the body's fit puts the joint more
// than kMaxDigitisedFitM from its triangulated position (the model's segment
// lengths are a few cm off at most for a customised model).
constexpr double kMaxDigitisedRmsPx = 10.0;
constexpr double kMaxDigitisedFitM = 0.10;

std::string Fixed(double v, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

body::Pose PoseFromDigitised(const Session& s, const camera::CameraSet& cameras, std::vector<std::string>* warnings) {
  const std::vector<std::string> known = body::PointNames(s.model);
  std::map<std::string, std::vector<camera::Observation>> by_name;
  for (std::size_t i = 0; i < s.cameras.size(); ++i) {
    if (s.cameras[i].digitised.empty()) continue;
    const camera::Camera& cam = cameras[i];
    for (const camera::ImagePoint& p : camera::ReadImagePoints(s.cameras[i].digitised)) {
      // Pixel centres are integers: the image spans -0.5 .. size - 0.5.
      if (p.uv.x < -0.5 || p.uv.y < -0.5 || p.uv.x > cam.width - 0.5 || p.uv.y > cam.height - 0.5)
        throw InputError(s.cameras[i].digitised, p.name,
                         "point at (" + track::ShortestDouble(p.uv.x) + ", " + track::ShortestDouble(p.uv.y) + ") is outside the " +
                             std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                             " image of camera '" + cam.name + "': coordinates not in pixels, or another camera's file?");
      if (std::find(known.begin(), known.end(), p.name) == known.end())
        throw InputError(s.cameras[i].digitised, p.name, "unknown joint centre (the model's: " + CommaList(known) + ")");
      by_name[p.name].push_back({i, p.uv});
    }
  }
  std::map<std::string, glm::dvec3> points;
  for (const auto& [name, obs] : by_name) {
    if (obs.size() < 2) continue;
    points[name] = camera::Triangulate(cameras, obs);
    const double rms = camera::ReprojectionRms(cameras, obs, points[name]);
    if (warnings && !(rms <= kMaxDigitisedRmsPx))
      warnings->push_back(s.file + ": camera.digitised: " + name + ": its " + std::to_string(obs.size()) +
                          " views' rays miss each other by " + Fixed(rms, 1) +
                          " px RMS (mislabelled, left and right swapped, or from another frame?)");
  }
  if (points.size() < 3)
    throw InputError(s.file, "camera.digitised",
                     "only " + std::to_string(points.size()) + " joint centres are seen in >= 2 views (need >= 3)");
  const body::IkResult fit = body::SolveIk(s.model, body::MakeTargets(s.model, points), body::ZeroPose(s.model));
  if (warnings && !(fit.max_error <= kMaxDigitisedFitM)) {
    const std::vector<std::string> names = body::PointNames(s.model);
    std::size_t worst = 0;  // the largest error among the points with a target (NaN: none)
    for (std::size_t i = 0; i < fit.point_error.size(); ++i)
      if (!std::isnan(fit.point_error[i]) && !(fit.point_error[i] <= fit.point_error[worst])) worst = i;
    warnings->push_back(s.file + ": camera.digitised: " + names[worst] + ": the body's fit is " +
                        Fixed(fit.point_error[worst], 3) + " m from its triangulated position (" +
                        Fixed(fit.rms_error, 3) + " m RMS over " + std::to_string(fit.targets) +
                        " points): a mislabelled point, or a model not customised to the subject; the track starts "
                        "from this fit");
  }
  return fit.pose;
}

}  // namespace

body::Pose InitialPose(const Session& session, const camera::CameraSet& cameras, std::vector<std::string>* warnings) {
  const body::Pose pose =
      session.initial.pose_csv.empty() ? PoseFromDigitised(session, cameras, warnings) : PoseFromCsv(session);
  const std::vector<std::string> bad = body::LimitViolations(session.model, pose);
  if (!bad.empty()) {
    throw InputError(session.file, "initial", "initial pose outside the limits: " + CommaList(bad));
  }
  // A calibration in other units (mm for m), or a start pose of another
  // set-up, puts the body outside every image: the search would then chase
  // nothing and write garbage. Refused when no joint centre or tip projects
  // within half an image of any camera's image (lenient: a close-up camera
  // may see the body between its joints).
  const std::vector<glm::dvec3> centres = body::JointCentres(session.model, pose);
  bool seen = false;
  for (const camera::Camera& c : cameras)
    for (const glm::dvec3& x : centres)
      if (const auto p = camera::Project(c, x))
        seen = seen || (std::abs(p->x - 0.5 * (c.width - 1)) <= c.width && std::abs(p->y - 0.5 * (c.height - 1)) <= c.height);
  if (!seen) {
    char root[96];
    std::snprintf(root, sizeof root, "%.3f, %.3f, %.3f", pose.dof[0], pose.dof[1], pose.dof[2]);
    throw InputError(session.file, "initial",
                     "the initial pose (root at " + std::string(root) + " m) is in no camera's image: check that the "
                     "calibration " + session.calibration + " is in metres and belongs to these images");
  }
  return pose;
}

}  // namespace ellitrack::track
