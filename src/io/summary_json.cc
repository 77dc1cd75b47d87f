#include "io/summary_json.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/error.h"

namespace ellitrack::io {
namespace {

constexpr const char* kFormat = "ellitrack-summary";
constexpr int kVersion = 1;
const std::set<std::string> kReservedTop = {"format", "version", "frames", "totals"};
const std::set<std::string> kRecordKeys = {"frame", "time", "score", "evaluations", "wall_s"};

nlohmann::json RecordToJson(const FrameRecord& r) {
  nlohmann::json j = r.extra;
  j["frame"] = r.frame;
  j["time"] = r.time;
  j["score"] = std::isfinite(r.score) ? nlohmann::json(r.score) : nlohmann::json(nullptr);
  j["evaluations"] = r.evaluations;
  j["wall_s"] = r.wall_s;
  return j;
}

FrameRecord RecordFromJson(const nlohmann::json& j, const std::string& path, const std::string& where) {
  if (!j.is_object()) throw InputError(path, where, "not an object");
  auto number = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key)) throw InputError(path, where + "." + key, "missing");
    const auto& v = j.at(key);
    if (!v.is_number() && !(v.is_null() && std::string(key) == "score"))
      throw InputError(path, where + "." + key, "not a number");
    return v;
  };
  FrameRecord r;
  if (!number("frame").is_number_integer()) throw InputError(path, where + ".frame", "not an integer");
  r.frame = j.at("frame").get<int>();
  r.time = number("time").get<double>();
  r.score = number("score").is_null() ? std::nan("") : j.at("score").get<double>();
  r.evaluations = number("evaluations").get<long long>();
  r.wall_s = number("wall_s").get<double>();
  for (const auto& [key, value] : j.items())
    if (!kRecordKeys.count(key)) r.extra[key] = value;
  return r;
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string temp = path + ".tmp";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(temp, "", "cannot open for writing");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      std::filesystem::remove(temp, ignored);  // a failed write leaves nothing behind
      throw InputError(temp, "", "write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw InputError(path, "", "cannot replace with " + temp + ": " + ec.message());
  }
}

SummaryJson::SummaryJson(std::string path) : path_(std::move(path)) {}

void SummaryJson::Set(const std::string& key, nlohmann::json value) {
  if (kReservedTop.count(key)) throw InvalidArgument("summary.json: key '" + key + "' is reserved");
  top_[key] = std::move(value);
}

void SummaryJson::AddFrame(FrameRecord record) {
  if (!frames_.empty() && record.frame <= frames_.back().frame)
    throw InvalidArgument(path_ + ": frame " + std::to_string(record.frame) + " recorded after frame " +
                          std::to_string(frames_.back().frame));
  if (!record.extra.is_object()) throw InvalidArgument(path_ + ": FrameRecord::extra must be a JSON object");
  for (const auto& key : kRecordKeys)
    if (record.extra.contains(key)) throw InvalidArgument(path_ + ": FrameRecord::extra repeats '" + key + "'");
  frames_.push_back(std::move(record));
  Write();
}

nlohmann::json SummaryJson::ToJson() const {
  nlohmann::json j = top_;
  j["format"] = kFormat;
  j["version"] = kVersion;
  nlohmann::json frames = nlohmann::json::array();
  long long evaluations = 0;
  double wall = 0.0;
  for (const auto& r : frames_) {
    frames.push_back(RecordToJson(r));
    evaluations += r.evaluations;
    wall += r.wall_s;
  }
  j["frames"] = std::move(frames);
  const size_t n = frames_.size();
  j["totals"] = {{"frames", n},
                 {"evaluations", evaluations},
                 {"wall_s", wall},
                 {"mean_wall_s", n ? wall / static_cast<double>(n) : 0.0}};
  return j;
}

void SummaryJson::Write() const { WriteFileAtomically(path_, ToJson().dump(2) + "\n"); }

SummaryJson SummaryJson::Load(const std::string& path, std::optional<int> keep_through) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, "", std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != kFormat)
    throw InputError(path, "format", std::string("not an ellitrack summary (expected \"") + kFormat + "\")");
  if (!j.contains("version") || j["version"] != kVersion)
    throw InputError(path, "version", "unsupported version (expected " + std::to_string(kVersion) + ")");
  if (!j.contains("frames") || !j["frames"].is_array()) throw InputError(path, "frames", "missing or not an array");
  SummaryJson summary(path);
  for (const auto& [key, value] : j.items())
    if (!kReservedTop.count(key)) summary.top_[key] = value;
  for (size_t i = 0; i < j["frames"].size(); ++i) {
    FrameRecord r = RecordFromJson(j["frames"][i], path, "frames[" + std::to_string(i) + "]");
    if (keep_through && r.frame > *keep_through) break;
    if (!summary.frames_.empty() && r.frame <= summary.frames_.back().frame)
      throw InputError(path, "frames[" + std::to_string(i) + "].frame", "not after the previous frame");
    summary.frames_.push_back(std::move(r));
  }
  return summary;
}

}  // namespace ellitrack::io
