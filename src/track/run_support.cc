#include "track/run_support.h"

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/folder.h"
#include "engine/cpu_engine.h"
#include "engine/gpu_engine.h"

namespace ellitrack::track::run_support {

body::Pose PoseAsWritten(const std::vector<body::Limits>& limits, const std::vector<double>& dof) {
  body::Pose pose{dof};
  for (std::size_t d = 0; d < pose.dof.size() && d < limits.size(); ++d) {
    const double tolerance = d < 3 ? 0.51e-5 : 0.51e-3;
    if (pose.dof[d] < limits[d].min && pose.dof[d] >= limits[d].min - tolerance) pose.dof[d] = limits[d].min;
    if (pose.dof[d] > limits[d].max && pose.dof[d] <= limits[d].max + tolerance) pose.dof[d] = limits[d].max;
  }
  return pose;
}

nlohmann::json DofNamesJson(const body::BodyModel& model, const std::vector<int>& dofs) {
  const std::vector<std::string> names = body::DofNames(model);
  nlohmann::json out = nlohmann::json::array();
  for (int d : dofs) out.push_back(names.at(static_cast<std::size_t>(d)));
  return out;
}

double SecondsSince(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

EngineHolder MakeEngine(const std::string& device) {
  EngineHolder h;
  if (device == "cpu") {
    h.engine = std::make_unique<engine::CpuEngine>();
  } else {
    h.context = std::make_unique<engine::VulkanContext>(engine::ContextOptions{device});
    h.engine = std::make_unique<engine::GpuEngine>(*h.context);
  }
  return h;
}

std::vector<io::CsvColumn> SensitivityColumns(const body::BodyModel& model) {
  std::vector<io::CsvColumn> columns;
  for (const std::string& name : body::DofNames(model)) columns.push_back({name, 2});
  return columns;
}

io::FrameRange Range(const std::string& text, int frame_count, const std::string& file, const std::string& key) {
  try {
    return io::ParseFrameRange(text, frame_count);
  } catch (const InvalidArgument& e) {
    throw InputError(file, key, e.what());
  }
}

namespace {
// Whether the CSV at `path` holds a line after its header.
bool HasRows(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  return in && std::getline(in, line) && std::getline(in, line) && !line.empty();
}
}  // namespace

void KeepEarlierResults(const std::string& out, const std::vector<std::string>& entries, const std::string& what,
                        const std::function<bool(const std::string&)>& ours) {
  namespace fs = std::filesystem;
  const fs::path dir(out);
  if (!HasRows(dir / "pose.csv")) return;
  const fs::path previous = dir / "previous";
  std::error_code ec;
  if (fs::exists(fs::symlink_status(previous, ec))) {
    if (!fs::is_directory(fs::symlink_status(previous, ec)))
      throw InputError(previous.string(), "", "is not a folder: move it away (a fresh run keeps the " + what + " there)");
    for (fs::directory_iterator it(previous, ec), end; !ec && it != end; it.increment(ec))
      if (!ours(it->path().filename().string()))
        throw InputError(previous.string(), "", "holds " + it->path().filename().string() +
                                                    ", which no run put there: move the folder away (a fresh run "
                                                    "replaces it with the " + what + ")");
    fs::remove_all(previous, ec);
    if (ec) throw InputError(previous.string(), "", "cannot remove it to keep the " + what + ": " + ec.message());
  }
  CreateFolder(previous.string(), "folder for the " + what);
  for (const std::string& entry : entries) {
    if (!fs::exists(dir / entry, ec)) continue;
    const fs::path to = previous / entry;
    if (to.has_parent_path() && to.parent_path() != previous) CreateFolder(to.parent_path().string(), "folder for the " + what);
    fs::rename(dir / entry, to, ec);
    if (ec) throw InputError((dir / entry).string(), "", "cannot move it to " + to.string() + ": " + ec.message());
  }
}

void Warn(const std::function<void(const std::string&)>& warn, const std::vector<std::string>& lines) {
  if (warn)
    for (const std::string& l : lines) warn(l);
}

nlohmann::json LightingJson(const engine::Lighting& lighting) {
  nlohmann::json lights = nlohmann::json::array();
  for (const engine::Light& l : lighting.lights)
    lights.push_back({{"position", {l.position_world.x, l.position_world.y, l.position_world.z}},
                      {"direction", {l.direction_world.x, l.direction_world.y, l.direction_world.z}},
                      {"cone_half_angle", l.cone_half_angle_deg},
                      {"penumbra", l.penumbra_deg},
                      {"intensity", l.intensity}});
  return {{"ambient", lighting.ambient}, {"lights", lights}};
}

nlohmann::json ScoreJson(const ScoreOptions& score) {
  return {{"rgb", score.weights.rgb},
          {"norm", score.weights.norm},
          {"background", score.weights.background},
          {"uncovered_cost", score.uncovered_cost}};
}

const char* FieldsName(const Session& s) {
  return s.fields ? (*s.fields == io::FieldOrder::kTopFirst ? "top" : "bottom") : "off";
}

nlohmann::json CamerasJson(const Session& s, const SessionInputs& in) {
  nlohmann::json cams = nlohmann::json::array();
  for (std::size_t i = 0; i < s.cameras.size(); ++i)
    cams.push_back({{"name", in.cameras()[i].name},
                    {"input", s.cameras[i].input},
                    {"first_index", s.cameras[i].first_index},
                    {"background", s.cameras[i].background}});
  return cams;
}

}  // namespace ellitrack::track::run_support
