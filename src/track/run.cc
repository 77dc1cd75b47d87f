#include "track/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "body/kinematics.h"
#include "core/error.h"
#include "core/folder.h"
#include "engine/context.h"
#include "io/image_file.h"
#include "io/montage.h"
#include "io/result_csv.h"
#include "io/summary_json.h"
#include "track/frame_tracker.h"
#include "track/run_support.h"
#include "track/session_inputs.h"

namespace ellitrack::track {

namespace {

using namespace run_support;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;



cv::Mat RgbMat(const std::vector<std::uint8_t>& rgb, int width, int height) {
  return cv::Mat(height, width, CV_8UC3, const_cast<std::uint8_t*>(rgb.data())).clone();
}

// Segment ids as colours: id k gets hue k * 137.5 deg (well separated), no model black.
cv::Mat SegmentMat(const engine::Render& r) {
  cv::Mat out(r.height, r.width, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      const int id = r.segment[static_cast<std::size_t>(y * r.width + x)];
      if (id == 255) continue;
      const double h = std::fmod(id * 137.5, 360.0) / 60.0;
      const double f = h - std::floor(h);
      const std::uint8_t hi = 230, lo = 40, up = static_cast<std::uint8_t>(lo + f * (hi - lo)),
                         dn = static_cast<std::uint8_t>(hi - f * (hi - lo));
      const cv::Vec3b c[6] = {{hi, up, lo}, {dn, hi, lo}, {lo, hi, up}, {lo, dn, hi}, {up, lo, hi}, {hi, lo, dn}};
      out.at<cv::Vec3b>(y, x) = c[static_cast<int>(h) % 6];
    }
  return out;
}

std::string FrameName(int frame) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06d", frame);
  return buf;
}

std::vector<engine::Render> RenderPose(engine::Engine& engine, const body::BodyModel& model, const body::Pose& pose) {
  return engine.RenderViews(body::PoseEllipsoids(model, pose), ~std::uint64_t{0}, 0);
}

nlohmann::json Settings(const Session& s, const SessionInputs& in, const io::FrameRange& range) {
  nlohmann::json cams = CamerasJson(s, in);
  for (std::size_t i = 0; i < cams.size(); ++i) cams[i]["size"] = {in.views()[i].width, in.views()[i].height};
  return {{"session", s.file},
          {"calibration", s.calibration},
          {"model", s.model_file},
          {"cameras", cams},
          {"frames", {range.begin, range.end}},
          {"rate", in.rate()},
          {"fields", FieldsName(s)},
          {"score", ScoreJson(s.score)},
          {"prediction",
           {{"max_change_m", s.prediction.max_change_m},
            {"max_change_deg", s.prediction.max_change_deg},
            {"hold", DofNamesJson(s.model, s.prediction.hold)}}},
          {"lighting", LightingJson(SessionLighting(s, in.cameras()))},
          {"schedule", s.schedule_text}};
}


nlohmann::json FrameExtra(const FrameResult& r) {
  nlohmann::json stage_s = nlohmann::json::object(), level_s = nlohmann::json::object();
  nlohmann::json stage_evaluations = nlohmann::json::object(), level_evaluations = nlohmann::json::object();
  for (const StageTiming& t : r.stages) {
    stage_s[t.stage] = stage_s.value(t.stage, 0.0) + t.wall_s;
    stage_evaluations[t.stage] = stage_evaluations.value(t.stage, 0L) + t.evaluations;
    const std::string level = std::to_string(t.level);
    level_s[level] = level_s.value(level, 0.0) + t.wall_s;
    level_evaluations[level] = level_evaluations.value(level, 0L) + t.evaluations;
  }
  nlohmann::json runs = nlohmann::json::array();  // every stage run, in order
  for (const StageTiming& t : r.stages)
    runs.push_back({{"stage", t.stage},
                    {"round", t.round},
                    {"level", t.level},
                    {"evaluations", t.evaluations},
                    {"score_calls", t.score_calls},
                    {"score", t.score},
                    {"wall_s", t.wall_s}});
  return {{"score_calls", r.score_calls},
          {"stages", runs},
          {"stage_s", stage_s},
          {"level_s", level_s},
          {"stage_evaluations", stage_evaluations},
          {"level_evaluations", level_evaluations}};
}


// Where a resumed run starts: the frames pose.csv and joints.csv both hold
// (their longest common run of frames from the first; later rows dropped),
// the last two poses as written, and summary.json (if any) loaded up to
// there. Every file is read and checked before any is cut, so a malformed
// one leaves them all as they were.
struct ResumeState {
  std::optional<int> last_frame;
  std::vector<body::Pose> history;
  std::optional<io::SummaryJson> summary;
  // The cuts to make (file, bytes kept), made by Cut() once everything else
  // that can fail before the first frame has been done.
  std::vector<std::pair<std::string, std::optional<std::uintmax_t>>> cuts;

  void Cut() const {
    for (const auto& [path, cut_to] : cuts) io::CutForResume(path, cut_to);
  }
};

ResumeState PrepareResume(const Session& s, const std::string& out, const std::function<void(const std::string&)>& warn) {
  const std::vector<std::string> dofs = body::DofNames(s.model), joints = body::PointNames(s.model);
  const std::string pose_path = (fs::path(out) / "pose.csv").string();
  const std::string joints_path = (fs::path(out) / "joints.csv").string();
  const std::string sensitivity_path = (fs::path(out) / "sensitivity.csv").string();
  const std::string summary_path = (fs::path(out) / "summary.json").string();
  io::PoseResume pose = io::InspectPoseCsvResume(pose_path, dofs);
  io::JointsResume jr = io::InspectJointsCsvResume(joints_path, joints);
  const std::size_t rows_in_pose = pose.table.rows.size(), rows_in_joints = jr.table.rows.size();
  std::size_t common = 0;
  while (common < pose.table.rows.size() && common < jr.table.rows.size() &&
         pose.table.rows[common].frame == jr.table.rows[common].frame)
    ++common;
  std::string lacking = rows_in_pose > rows_in_joints ? joints_path : pose_path;
  // summary.json is written last for each frame: a frame without its record
  // there is tracked again, so the resumed summary is whole.
  // A missing summary.json holds no frame: everything is tracked again.
  ResumeState state;
  {
    int last = std::numeric_limits<int>::min();
    if (fs::exists(summary_path)) {
      const io::SummaryJson written = io::SummaryJson::Load(summary_path);
      if (!written.frames().empty()) last = written.frames().back().frame;
    }
    const std::size_t before = common;
    while (common > 0 && pose.table.rows[common - 1].frame > last) --common;
    if (common < before) lacking = summary_path + (fs::exists(summary_path) ? "" : " (missing)");
  }
  // Frames ascend in every file (checked), so this keeps exactly the common run.
  const int keep = common > 0 ? pose.table.rows[common - 1].frame : std::numeric_limits<int>::min();
  pose = io::InspectPoseCsvResume(pose_path, dofs, keep);
  jr = io::InspectJointsCsvResume(joints_path, joints, keep);
  std::optional<io::ResumePoint> sensitivity;
  if (s.output.sensitivity && fs::exists(sensitivity_path))
    sensitivity = io::InspectFrameCsvResume(sensitivity_path, SensitivityColumns(s.model), keep);
  else if (s.output.sensitivity && pose.last_frame && warn)
    warn(sensitivity_path + ": missing; its rows start at the resumed frame " + std::to_string(*pose.last_frame + 1));
  if (fs::exists(summary_path)) state.summary = io::SummaryJson::Load(summary_path, keep);
  if (warn && common < std::max(rows_in_pose, rows_in_joints))
    warn((rows_in_pose >= rows_in_joints ? pose_path : joints_path) + ": " +
         std::to_string(std::max(rows_in_pose, rows_in_joints) - common) + " complete row(s) after frame " +
         (common > 0 ? std::to_string(keep) : std::string("none")) + " dropped: " + lacking +
         " lacks them; they are tracked again");
  state.cuts = {{pose_path, pose.cut_to}, {joints_path, jr.cut_to}};
  if (sensitivity) state.cuts.emplace_back(sensitivity_path, sensitivity->cut_to);
  state.last_frame = pose.last_frame;
  const auto& rows = pose.table.rows;
  for (std::size_t i = rows.size() > 2 ? rows.size() - 2 : 0; i < rows.size(); ++i)
    state.history.push_back(body::Pose{rows[i].dof});
  return state;
}

// What an earlier track left in `out` that a fresh run would overwrite or
// make stale: its CSVs and summary, its refinement (refined/), its montages
// (montage_*.avi and the PNG fallback folders montage_*_png) and its
// per-view PNGs (images/<camera>/NNNNNN_model.png, _target.png). Other
// files, such as inputs kept in the same folder, are not named.
// The track's result files and folders by name (with images/ and the
// montage_* entries, what a fresh run moves into previous/).
const std::vector<std::string> kTrackResults = {"pose.csv", "joints.csv", "sensitivity.csv", "summary.json", "refined"};

// Whether `name`, at the top of previous/, is one of those.
bool IsTrackResult(const std::string& name) {
  return std::find(kTrackResults.begin(), kTrackResults.end(), name) != kTrackResults.end() || name == "images" ||
         name.starts_with("montage_");
}

std::vector<std::string> EarlierTrackEntries(const std::string& out, const SessionInputs& in) {
  std::vector<std::string> entries = kTrackResults;
  std::error_code ec;
  auto names_in = [&](const fs::path& dir) {
    std::vector<std::string> names;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) names.push_back(it->path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  for (const std::string& name : names_in(out))
    if (name.starts_with("montage_") &&
        (name.ends_with(".avi") || (name.ends_with("_png") && fs::is_directory(fs::path(out) / name, ec))))
      entries.push_back(name);
  for (const camera::Camera& c : in.cameras()) {
    const fs::path dir = fs::path(out) / "images" / c.name;
    if (!fs::is_directory(dir, ec)) continue;
    for (const std::string& name : names_in(dir)) {
      const std::size_t digits = name.find('_');  // FrameName: 6 digits, more from frame 1 000 000 on
      const bool ours = digits != std::string::npos && digits >= 6 &&
                        std::all_of(name.begin(), name.begin() + static_cast<std::ptrdiff_t>(digits),
                                    [](char ch) { return ch >= '0' && ch <= '9'; }) &&
                        (name.substr(digits) == "_model.png" || name.substr(digits) == "_target.png");
      if (ours) entries.push_back((fs::path("images") / c.name / name).string());
    }
  }
  return entries;
}

// Writes the per-view PNGs and montage frames of one finished frame.
class ImageOutputs {
 public:
  ImageOutputs(const Session& s, const SessionInputs& in, const std::string& out, std::optional<io::FrameRange> images,
               int first_frame, bool resumed)
      : in_(in), out_(out), images_(images) {
    if (!s.output.montage) return;
    for (const camera::Camera& c : in.cameras()) {
      const std::string name = "montage_" + c.name + (resumed ? "_from" + std::to_string(first_frame) : "") + ".avi";
      montages_.push_back(std::make_unique<io::MontageVideoWriter>(
          (fs::path(out) / name).string(), io::MontageOptions{in.rate(), "MJPG", s.output.montage_scale}));
    }
  }

  // Whether frame `frame` gets any image (a PNG or a montage frame).
  bool Wants(int frame) const { return !montages_.empty() || Png(frame); }

  void Write(int frame, const engine::FrameImages& targets, const std::vector<engine::Render>& renders) {
    const bool png = Png(frame);
    for (std::size_t v = 0; v < renders.size(); ++v) {
      const engine::Render& r = renders[v];
      const cv::Mat model = RgbMat(r.model_rgb, r.width, r.height);
      const cv::Mat masked = RgbMat(r.target_through_mask_rgb, r.width, r.height);
      if (png) {
        const fs::path dir = fs::path(out_) / "images" / in_.cameras()[v].name;
        CreateFolder(dir.string(), "output images folder");
        io::WritePng((dir / (FrameName(frame) + "_model.png")).string(), model);
        io::WritePng((dir / (FrameName(frame) + "_target.png")).string(), masked);
      }
      if (!montages_.empty()) montages_[v]->Write({targets.target(0, static_cast<int>(v)), model, masked});
    }
  }

  bool Png(int frame) const { return images_ && frame >= images_->begin && frame < images_->end; }

  // One line per montage that fell back to PNGs.
  std::vector<std::string> Close() {
    std::vector<std::string> notes;
    for (auto& m : montages_) {
      m->Close();
      if (!m->note().empty()) notes.push_back(m->note());
    }
    return notes;
  }

 private:
  const SessionInputs& in_;
  std::string out_;
  std::optional<io::FrameRange> images_;
  std::vector<std::unique_ptr<io::MontageVideoWriter>> montages_;
};



}  // namespace

RunSummary RunTrack(const Session& s, const RunOptions& options) {
  const auto start_time = Clock::now();
  SessionInputs in(s);
  Warn(options.warn, in.warnings());
  const io::FrameRange range = options.frames.empty() ? Range(s.frames, in.frame_count(), s.file, "frames")
                                                      : Range(options.frames, in.frame_count(), "--frames", "");
  // Checked with the other keys, before any output is touched.
  std::optional<io::FrameRange> images;
  if (!s.output.images.empty()) images = Range(s.output.images, in.frame_count(), s.file, "output.images");
  const std::string out = options.out_dir.empty() ? s.output.folder : options.out_dir;
  const std::string out_field = options.out_dir.empty() ? "output.folder of " + s.file : "--out";
  RefuseIfPresent(out, "truth.csv", out_field,
                  "the folder holds a synthetic truth (ellitrack synth), whose joints.csv the track would replace: "
                  "track into another folder");
  CreateFolder(out, out_field);
  const std::string pose_path = (fs::path(out) / "pose.csv").string();
  const std::string joints_path = (fs::path(out) / "joints.csv").string();
  const std::string summary_path = (fs::path(out) / "summary.json").string();

  ResumeState resume;
  if (options.resume) resume = PrepareResume(s, out, options.warn);
  int first = range.begin;
  if (resume.last_frame) {
    if (*resume.last_frame + 1 < range.begin)
      throw InputError(pose_path, "", "ends at frame " + std::to_string(*resume.last_frame) +
                                          ", before the range start " + std::to_string(range.begin) + ": cannot resume");
    first = *resume.last_frame + 1;
  }
  RunSummary summary;
  summary.first_frame = first;
  if (first >= range.end) {  // nothing left
    resume.Cut();
    return summary;
  }

  std::vector<std::string> start_warnings;
  const body::Pose initial = resume.history.empty() ? InitialPose(s, in.cameras(), &start_warnings) : resume.history.back();
  Warn(options.warn, start_warnings);
  EngineHolder engine = MakeEngine(options.device);
  engine.engine->SetScene(in.views(), SessionLighting(s, in.cameras()));
  summary.device = engine.engine->name();

  resume.Cut();  // nothing left to fail before the first frame but the writers
  // A fresh run keeps an earlier one's results in previous/ rather than overwriting them.
  if (!options.resume)
    KeepEarlierResults(out, EarlierTrackEntries(out, in), "earlier track", IsTrackResult);
  const auto mode = options.resume ? io::FrameCsvWriter::Mode::kAppend : io::FrameCsvWriter::Mode::kCreate;
  io::PoseCsvWriter pose_csv(pose_path, body::DofNames(s.model), mode);
  io::JointsCsvWriter joints_csv(joints_path, body::PointNames(s.model), mode);
  std::optional<io::FrameCsvWriter> sensitivity_csv;
  if (s.output.sensitivity) {
    sensitivity_csv.emplace((fs::path(out) / "sensitivity.csv").string(), SensitivityColumns(s.model), mode);
  } else if (!options.resume) {  // an earlier run's, beside this run's files, would pass for this one's
    std::error_code ignored;
    fs::remove(fs::path(out) / "sensitivity.csv", ignored);
  }
  io::SummaryJson json = resume.summary ? std::move(*resume.summary) : io::SummaryJson(summary_path);
  json.SetSettings(Settings(s, in, range));
  json.SetDevice(summary.device);
  ImageOutputs image_out(s, in, out, images, first, resume.last_frame.has_value());

  // One TrackSequence call per frame, the history being the poses as written
  // (rounded): an uninterrupted run then predicts exactly as a resumed one.
  SequenceOptions seq;
  seq.num_frames = 1;
  seq.history = resume.history;
  seq.track.score = s.score;
  if (s.output.sensitivity) seq.track.sensitivity = SensitivityOptions{};
  seq.prediction = s.prediction;
  std::shared_ptr<const engine::FrameImages> current;
  FramePrefetcher prefetch(in, range.end);
  double read_s = 0.0;  // waiting for the current frame's images (read ahead while the previous one was tracked)
  const auto track_start = Clock::now();
  const int total = range.end - first;
  for (int f = first; f < range.end; ++f) {
    seq.first_frame = f;
    TrackSequence(
        *engine.engine, s.model, s.schedule, initial, seq,
        [&](int frame) {
          const auto t0 = Clock::now();
          current = prefetch.Get(frame);
          read_s = SecondsSince(t0);
          return current;
        },
        [&](int frame, const FrameResult& r) {
          // Images first, the summary last: pose.csv is what --resume trusts.
          const auto t0 = Clock::now();
          if (image_out.Wants(frame)) image_out.Write(frame, *current, RenderPose(*engine.engine, s.model, r.pose));
          const double time = frame / in.rate();
          // sensitivity.csv before pose.csv: a resume trims a row that pose.csv lacks.
          if (sensitivity_csv) sensitivity_csv->Write(frame, time, r.sensitivity);
          pose_csv.Write(frame, time, r.pose.dof, r.score);
          joints_csv.Write(frame, time, body::JointCentres(s.model, r.pose));
          nlohmann::json extra = FrameExtra(r);
          extra["read_s"] = read_s;
          extra["write_s"] = SecondsSince(t0);
          json.AddFrame({frame, time, r.score, r.evaluations, r.wall_s, extra});
          seq.history.push_back(body::Pose{pose_csv.Rounded(r.pose.dof)});
          if (seq.history.size() > 2) seq.history.erase(seq.history.begin());
        });
    ++summary.frames;
    if (options.progress)
      options.progress({summary.frames, total, f, SecondsSince(track_start)});
    if (options.stop && options.stop->load() && f + 1 < range.end) {
      summary.interrupted = true;
      break;
    }
  }
  Warn(options.warn, image_out.Close());
  if (engine.context) summary.validation_messages = engine.context->TakeValidationMessages();
  summary.wall_s = SecondsSince(start_time);
  return summary;
}

int RunRender(const Session& s, const std::string& pose_csv, const std::string& out_dir, const std::string& frames,
              const std::string& device, const std::function<void(const std::string&)>& warn) {
  SessionInputs in(s);
  Warn(warn, in.warnings());
  const io::PoseTable table = io::ReadPoseCsv(pose_csv);
  io::RequireDofColumns(pose_csv, table.dof_names, body::DofNames(s.model));
  const io::FrameRange range = Range(frames.empty() ? ":" : frames, in.frame_count(), "--frames", "");
  const std::vector<body::Limits> limits = body::DofLimits(s.model);
  auto as_tracked = [&](const io::PoseRow& row) { return PoseAsWritten(limits, row.dof); };
  // Every row must have its images (unless --frames picks some), and some row must be drawn.
  int wanted = 0;
  for (const io::PoseRow& row : table.rows) {
    if (frames.empty() && (row.frame < 0 || row.frame >= in.frame_count()))
      throw InputError(pose_csv, "frame " + std::to_string(row.frame),
                       "not among the inputs' frames 0.." + std::to_string(in.frame_count() - 1) +
                           " (--frames A:B draws only some rows)");
    if (row.frame < range.begin || row.frame >= range.end) continue;
    ++wanted;
    // As track and synth refuse them: a pose no search could reach.
    if (const std::vector<std::string> out = body::LimitViolations(s.model, as_tracked(row)); !out.empty())
      throw InputError(pose_csv, "frame " + std::to_string(row.frame) + ": " + out.front(),
                       "outside the model's limits (ellitrack model lists them)");
  }
  if (wanted == 0)
    throw InputError(pose_csv, "", "no row for the frames " + std::to_string(range.begin) + ".." +
                                       std::to_string(range.end - 1) + ": nothing to draw");
  // Its pose.csv and joints.csv would replace another command's results.
  RefuseIfPresent(out_dir, "summary.json", "--out",
                  "the folder holds a track's results, whose pose.csv and joints.csv the render would replace: "
                  "render into another folder");
  RefuseIfPresent(out_dir, "truth.csv", "--out",
                  "the folder holds a synthetic truth (ellitrack synth), whose joints.csv the render would replace: "
                  "render into another folder");
  std::error_code ec;
  if (fs::equivalent(pose_csv, fs::path(out_dir) / "pose.csv", ec))
    throw InputError(pose_csv, "--out", "the render's pose.csv would replace its own input: render into another folder");
  EngineHolder engine = MakeEngine(device);
  engine.engine->SetScene(in.views(), SessionLighting(s, in.cameras()));
  CreateFolder(out_dir, "--out");
  // The poses again, each with the tracker's frame score on these images.
  io::PoseCsvWriter scored((fs::path(out_dir) / "pose.csv").string(), body::DofNames(s.model));
  io::JointsCsvWriter joints((fs::path(out_dir) / "joints.csv").string(), body::PointNames(s.model));
  EngineObjective objective(*engine.engine, s.model, s.score);
  const std::uint64_t all_segments = s.schedule.RenderedSegments(s.schedule.rounds.size(), 0);
  int drawn = 0;
  for (const io::PoseRow& row : table.rows) {
    if (row.frame < range.begin || row.frame >= range.end) continue;
    engine.engine->SetImages(
        std::make_shared<engine::FrameImages>(in.views(), in.ReadFrame(row.frame), in.backgrounds(), 1));
    const body::Pose pose[] = {as_tracked(row)};
    scored.Write(row.frame, row.time, pose[0].dof, objective.Evaluate(pose, all_segments, 0)[0]);
    joints.Write(row.frame, row.time, body::JointCentres(s.model, pose[0]));
    const auto renders = RenderPose(*engine.engine, s.model, pose[0]);
    for (std::size_t v = 0; v < renders.size(); ++v) {
      const engine::Render& r = renders[v];
      const fs::path dir = fs::path(out_dir) / in.cameras()[v].name;
      CreateFolder(dir.string(), "output folder");
      const std::string stem = (dir / FrameName(row.frame)).string();
      io::WritePng(stem + "_model.png", RgbMat(r.model_rgb, r.width, r.height));
      io::WritePng(stem + "_segment.png", SegmentMat(r));
      io::WritePng(stem + "_target.png", RgbMat(r.target_through_mask_rgb, r.width, r.height));
    }
    ++drawn;
  }
  return drawn;
}

}  // namespace ellitrack::track
