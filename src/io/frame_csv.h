// Per-frame result tables (pose.csv, joints.csv): writing row by row so an
// interrupted run keeps every finished frame, reading back, and resuming.
//
// Layout: a header line "frame,time,<value column names...>", then one line
// per frame "<frame>,<time>,<values...>", '\n' line ends, no quoting (names
// must not contain ',', '"' or line breaks). `frame` is an integer frame (or
// field) number, strictly increasing down the file; `time` is in seconds,
// written with 6 decimals. Each value column has a fixed number of decimals
// (CsvColumn::decimals), or the shortest text that reads back exactly when
// decimals < 0. A NaN value is written as an empty field; the reader accepts
// an empty field and "nan" (any case) as NaN, and refuses infinities.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <fstream>

namespace ellitrack::io {

struct CsvColumn {
  std::string name;
  int decimals = -1;  // digits after the point; < 0: shortest exact text
};

inline constexpr int kTimeDecimals = 6;

struct FrameRow {
  int frame = 0;
  double time = 0.0;            // seconds
  std::vector<double> values;   // one per value column, NaN for missing
  int line = 0;                 // 1-based line in the file it was read from
};

struct FrameTable {
  std::vector<std::string> names;  // value column names (after frame, time)
  std::vector<FrameRow> rows;
};

// Formats `value` as the CSV writes it ("" for NaN; no "-0.000").
std::string FormatCsvValue(double value, int decimals);
// The value a reader gets back after writing `value` with `decimals`.
double RoundAsWritten(double value, int decimals);

class FrameCsvWriter {
 public:
  enum class Mode {
    kCreate,  // create or overwrite the file and write the header
    kAppend,  // append to a file prepared by PrepareFrameCsvResume (header
              // written if the file is empty or absent)
  };
  // Throws InvalidArgument for no columns or a name with ',', '"' or a line
  // break, and InputError(path, "", ...) if the file cannot be opened or, in
  // kAppend mode, does not end with a complete line.
  FrameCsvWriter(const std::string& path, std::vector<CsvColumn> columns, Mode mode);

  // Writes one line and flushes it to the operating system (survives the
  // process being killed, not a power cut). `values` has one entry per
  // column. Throws InvalidArgument for a wrong count or a frame not after
  // the previous one written, InputError(path, ...) if the write fails.
  void Write(int frame, double time, const std::vector<double>& values);

  // The values as ReadFrameCsv will return them (rounded to each column's
  // decimals): a tracker that resumes from the file should continue from
  // these, so that an interrupted and resumed run equals an uninterrupted one.
  std::vector<double> Rounded(const std::vector<double>& values) const;

  const std::vector<CsvColumn>& columns() const { return columns_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<CsvColumn> columns_;
  std::ofstream out_;
  std::optional<int> last_frame_;
};

// The header line (without '\n') for `columns`.
std::string FrameCsvHeader(const std::vector<CsvColumn>& columns);

// Reads a whole table. Throws InputError(path, "line <n>[ column <c> (<name>)]",
// reason) for a missing file, a header not starting "frame,time", a wrong
// field count, a malformed number, a non-integer or non-increasing frame,
// or a last line without its '\n' (use PrepareFrameCsvResume to drop one).
FrameTable ReadFrameCsv(const std::string& path);

struct ResumePoint {
  FrameTable table;               // the complete rows kept in the file
  std::optional<int> last_frame;  // frame of the last kept row; none if no rows
  bool dropped_partial_line = false;  // a truncated last line was removed
  int dropped_rows = 0;               // complete rows removed (keep_through)
  std::optional<std::uintmax_t> cut_to;  // bytes the file keeps (none: it stays as it is)
};

// Prepares `path` for FrameCsvWriter(path, columns, kAppend) after an
// interrupted run: checks the header equals FrameCsvHeader(columns), drops a
// last line that lacks its '\n' (a write cut short by a crash), drops rows
// with frame > keep_through if given (to align pose.csv and joints.csv), and
// truncates the file after the last kept row. A missing file, or one holding
// only a partial header, becomes empty (nothing to resume). Any other
// malformed content throws InputError as ReadFrameCsv does, leaving the file
// untouched.
ResumePoint PrepareFrameCsvResume(const std::string& path, const std::vector<CsvColumn>& columns,
                                  std::optional<int> keep_through = std::nullopt);

// The same checks and result without changing the file (`cut_to` says what
// CutForResume will cut): a resumed run reads and checks all its files
// before it cuts any of them.
ResumePoint InspectFrameCsvResume(const std::string& path, const std::vector<CsvColumn>& columns,
                                  std::optional<int> keep_through = std::nullopt);
// Cuts `path` to `cut_to` bytes (a ResumePoint's), if any. Throws
// InputError when it cannot.
void CutForResume(const std::string& path, std::optional<std::uintmax_t> cut_to);

}  // namespace ellitrack::io
