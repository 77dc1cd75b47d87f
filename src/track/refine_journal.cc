#include "track/refine_journal.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <cstdio>
#include <sstream>

#include "core/error.h"
#include "io/summary_json.h"

namespace ellitrack::track {

namespace {

// Numbers as JSON numbers; NaN and the infinities (which JSON lacks) as
// the strings "nan", "inf", "-inf".
nlohmann::json Values(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) {
    if (std::isfinite(x)) a.push_back(x);
    else a.push_back(std::isnan(x) ? "nan" : x > 0 ? "inf" : "-inf");
  }
  return a;
}

std::vector<double> ValuesFrom(const nlohmann::json& a) {
  std::vector<double> v;
  for (const nlohmann::json& x : a) {
    if (x.is_number()) v.push_back(x.get<double>());
    else if (x == "nan") v.push_back(std::numeric_limits<double>::quiet_NaN());
    else if (x == "inf") v.push_back(std::numeric_limits<double>::infinity());
    else if (x == "-inf") v.push_back(-std::numeric_limits<double>::infinity());
    else throw nlohmann::json::type_error::create(302, "a value is neither a number nor nan/inf/-inf", &x);
  }
  return v;
}

nlohmann::json ToJson(const JournalEntry& e) {
  return {{"variant", e.variant},
          {"pass", e.pass},
          {"index", e.index},
          {"pose", Values(e.pose)},
          {"sensitivity", Values(e.sensitivity)},
          {"record", e.record}};
}

void WriteLine(std::ofstream& out, const nlohmann::json& j, const std::string& path) {
  out << j.dump() << '\n';
  out.flush();
  if (!out) throw InputError(path, "", "cannot write the refinement journal");
}

std::ofstream OpenForWriting(const std::string& path, std::ios::openmode mode) {
  std::ofstream out(path, mode);
  if (!out) throw InputError(path, "", "cannot open the refinement journal for writing");
  return out;
}

// The entry on line `line` (1-based) of `path`, checked.
JournalEntry ParseEntry(const nlohmann::json& j, const std::string& path, std::size_t line, std::size_t dof_count) {
  const std::string where = "line " + std::to_string(line);
  try {
    JournalEntry e;
    e.variant = j.at("variant").get<int>();
    e.pass = j.at("pass").get<int>();
    e.index = j.at("index").get<int>();
    e.pose = ValuesFrom(j.at("pose"));
    e.sensitivity = ValuesFrom(j.at("sensitivity"));
    e.record = j.at("record");
    if (!e.record.is_object()) throw InputError(path, where + ": record", "must be an object");
    const nlohmann::json& score = e.record.at("score");  // NaN is written as null
    e.score = score.is_null() ? std::numeric_limits<double>::quiet_NaN() : score.get<double>();
    e.improved = e.record.at("improved").get<bool>();
    if (e.pose.size() != dof_count)
      throw InputError(path, where + ": pose",
                       std::to_string(e.pose.size()) + " values, the model has " + std::to_string(dof_count) + " DoF");
    // The searches never write a non-finite pose; one here would reach the
    // files before the kinematics refused it.
    for (std::size_t d = 0; d < e.pose.size(); ++d)
      if (!std::isfinite(e.pose[d]))
        throw InputError(path, where + ": pose[" + std::to_string(d) + "]", "not a finite number");
    return e;
  } catch (const nlohmann::json::exception& ex) {
    throw InputError(path, where, std::string("malformed journal entry (") + ex.what() + ")");
  }
}

}  // namespace

RefineJournal::RefineJournal(std::string path, std::vector<JournalEntry> entries)
    : path_(std::move(path)), entries_(std::move(entries)) {}

RefineJournal RefineJournal::Create(const std::string& path, const nlohmann::json& header) {
  RefineJournal j(path, {});
  j.out_ = OpenForWriting(path, std::ios::trunc);
  WriteLine(j.out_, header, path);
  return j;
}

RefineJournal RefineJournal::Resume(const std::string& path, const nlohmann::json& header, std::size_t dof_count) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read the refinement journal");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  // Complete lines only: a last line without its newline was cut short.
  std::vector<std::string> lines;
  std::size_t complete = 0;  // bytes of the complete lines
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;
    lines.push_back(text.substr(begin, end - begin));
    complete = end + 1;
    begin = end + 1;
  }
  if (lines.empty()) throw InputError(path, "line 1", "no header: refine without --resume to start again");
  nlohmann::json stored;
  try {
    stored = nlohmann::json::parse(lines[0]);
  } catch (const nlohmann::json::exception&) {
    throw InputError(path, "line 1", "malformed header: refine without --resume to start again");
  }
  if (!stored.is_object() || !stored.contains("journal") || stored["journal"] != kJournalFormat)
    throw InputError(path, "line 1: journal",
                     "format " + (stored.is_object() && stored.contains("journal") ? stored["journal"].dump() : "unknown") +
                         ", this ellitrack reads format " + std::to_string(kJournalFormat) +
                         " only: refine without --resume to start again");
  for (const auto& [key, value] : header.items())
    if (!stored.contains(key) || stored[key] != value)
      throw InputError(path, "line 1: " + key,
                       "differs from this run's (" + value.dump().substr(0, 60) +
                           "): the journal belongs to another refinement; refine without --resume to start again");
  // And the other way: a setting the journal's run had that this one lacks
  // (a key written only when an option is on).
  for (const auto& [key, value] : stored.items())
    if (!header.contains(key))
      throw InputError(path, "line 1: " + key,
                       "is " + value.dump().substr(0, 60) +
                           " in the journal and not set in this run: the journal belongs to another refinement; refine "
                           "without --resume to start again");
  std::vector<JournalEntry> entries;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(lines[k]);
    } catch (const nlohmann::json::exception&) {
      throw InputError(path, "line " + std::to_string(k + 1), "not a JSON object");
    }
    entries.push_back(ParseEntry(j, path, k + 1, dof_count));
  }
  RefineJournal journal(path, std::move(entries));
  // A cut-short last line is cut off (write and rename: an interruption
  // leaves the old file or the new one) before appending.
  if (complete < text.size()) io::WriteFileAtomically(path, text.substr(0, complete));
  journal.out_ = OpenForWriting(path, std::ios::app);
  return journal;
}

void RefineJournal::Append(const JournalEntry& entry) { WriteLine(out_, ToJson(entry), path_); }

std::string FileDigest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot read the file");
  std::uint64_t h = 1469598103934665603ull;
  char c;
  while (in.get(c)) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace ellitrack::track
