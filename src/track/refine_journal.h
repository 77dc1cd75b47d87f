// The refinement's journal, DIR/refined/journal.jsonl (JSON Lines): what an
// interrupted `ellitrack refine` needs to continue (--resume) and end with
// the same files as a run that was not interrupted.
//
// Line 1 is the header: the run's identity (an object of the inputs that
// decide the results: the source pose.csv's digest, the schedule, ...; the
// caller chooses the keys). Every further line is one frame of one pass, in
// the order the run visits them (the sweeps' rows as refinement 0's pass 0,
// each sweep in its direction, then refinement 0's pass 1 frame 0, 1, ..., its
// pass 2 frame 0, ..., then refinement 1's passes, ...), appended and
// flushed when the frame is done:
//   {"variant": k (0-based: the k-th refinement, RefineOptions::smoothness),
//    "pass": p (1-based; 0: the sweeps), "index": i (row of pose.csv, 0-based),
//    "pose": [DoF values, metres / degrees, body/model.h layout],
//    "sensitivity": [values, sensitivity.h layout; empty when not computed],
//    "record": {the frame's summary.json record: frame, searched, score, ...}}
// Doubles are written in their shortest exact form, so they read back
// exactly; NaN and infinities in sensitivity as "nan", "inf", "-inf"
// (Resume refuses a non-finite pose value, naming its line and index), a
// record's NaN score as null (read back as NaN).
#pragma once

#include <cstddef>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ellitrack::track {

// The format written in the header's "journal" key; Resume refuses others.
inline constexpr int kJournalFormat = 4;  // 4: the sweeps (session 9)

struct JournalEntry {
  int variant = 0;  // 0-based: which refinement (RefineOptions::smoothness value)
  int pass = 0;   // 1-based, within the refinement; 0: the sweeps (RefineOptions::sweeps)
  int index = 0;  // 0-based row of the source pose.csv
  std::vector<double> pose;
  std::vector<double> sensitivity;
  nlohmann::json record;  // an object
  // From record (read by Resume; Append writes the record as given).
  double score = 0.0;
  bool improved = false;
};

class RefineJournal {
 public:
  // A new journal at `path` holding `header` (an object); replaces any file there.
  static RefineJournal Create(const std::string& path, const nlohmann::json& header);

  // The journal at `path`, to continue. Its format must be kJournalFormat
  // and its header equal `header` key by key (InputError "<path>: line 1:
  // <key>: ..." otherwise), its entries
  // follow each other in visiting order with `dof_count` pose values (else
  // InputError naming the line). A last line cut short (an interrupted
  // write) is dropped. The file is rewritten with what was read, ready to
  // append. The file must exist (InputError otherwise).
  static RefineJournal Resume(const std::string& path, const nlohmann::json& header, std::size_t dof_count);

  // Entries read by Resume, in order (none for Create).
  const std::vector<JournalEntry>& entries() const { return entries_; }

  // Appends one entry and flushes it to the file.
  void Append(const JournalEntry& entry);

  const std::string& path() const { return path_; }

 private:
  RefineJournal(std::string path, std::vector<JournalEntry> entries);

  std::string path_;
  std::vector<JournalEntry> entries_;
  std::ofstream out_;
};

// FNV-1a (64 bit) of the file's bytes, as 16 hex digits: identifies a
// source file in a journal header. Throws InputError when unreadable.
std::string FileDigest(const std::string& path);

}  // namespace ellitrack::track
