#include "io/frame_csv.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string_view>

#include "core/error.h"

namespace ellitrack::io {
namespace {

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t pos = 0;
  while (true) {
    const size_t comma = line.find(',', pos);
    fields.push_back(line.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos));
    if (comma == std::string_view::npos) return fields;
    pos = comma + 1;
  }
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool IsNanText(std::string_view s) {
  if (s.empty()) return true;
  if (s.front() == '+' || s.front() == '-') s.remove_prefix(1);
  return s.size() == 3 && (s[0] | 0x20) == 'n' && (s[1] | 0x20) == 'a' && (s[2] | 0x20) == 'n';
}

// Parses the whole of `s` as a finite double; nullopt if malformed.
std::optional<double> ParseDouble(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double value = 0.0;
  const auto [ptr, err] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (err != std::errc() || ptr != s.data() + s.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::string Where(int line, size_t column, const std::string& name) {
  std::string where = "line " + std::to_string(line);
  if (column > 0) where += " column " + std::to_string(column) + " (" + name + ")";
  return where;
}

struct Parsed {
  FrameTable table;
  std::vector<size_t> row_end;  // byte offset just after each row's '\n'
  size_t header_end = 0;        // 0: no complete header line
  bool partial_last = false;    // content after the last '\n'
};

// Parses `content` (the whole file). A last line without '\n' is reported
// in partial_last and not parsed.
Parsed Parse(const std::string& path, const std::string& content) {
  Parsed parsed;
  size_t pos = 0;
  int line_number = 0;
  size_t field_count = 0;
  while (pos < content.size()) {
    const size_t newline = content.find('\n', pos);
    if (newline == std::string::npos) {
      parsed.partial_last = true;
      break;
    }
    ++line_number;
    std::string_view raw = std::string_view(content).substr(pos, newline - pos);
    if (line_number == 1 && raw.starts_with("\xEF\xBB\xBF")) raw.remove_prefix(3);  // a UTF-8 byte-order mark (Excel)
    const std::string_view line = Trim(raw);
    pos = newline + 1;
    const auto fields = SplitFields(line);
    if (line_number == 1) {
      if (fields.size() < 2 || Trim(fields[0]) != "frame" || Trim(fields[1]) != "time")
        throw InputError(path, "line 1", "header must start with 'frame,time'");
      for (size_t c = 2; c < fields.size(); ++c) {
        const std::string name(Trim(fields[c]));
        for (size_t k = 0; k < parsed.table.names.size(); ++k)
          if (parsed.table.names[k] == name)
            throw InputError(path, "line 1: column " + std::to_string(c + 1),
                             "duplicate column '" + name + "' (also column " + std::to_string(k + 3) + ")");
        parsed.table.names.push_back(name);
      }
      field_count = fields.size();
      parsed.header_end = pos;
      continue;
    }
    if (fields.size() != field_count)
      throw InputError(path, Where(line_number, 0, ""),
                       std::to_string(fields.size()) + " fields, expected " + std::to_string(field_count) +
                           " as in the header");
    FrameRow row;
    row.line = line_number;
    const std::string_view frame_text = Trim(fields[0]);
    const auto [ptr, err] = std::from_chars(frame_text.data(), frame_text.data() + frame_text.size(), row.frame);
    if (frame_text.empty() || err != std::errc() || ptr != frame_text.data() + frame_text.size())
      throw InputError(path, Where(line_number, 1, "frame"), "'" + std::string(frame_text) + "' is not an integer");
    if (row.frame < 0)
      throw InputError(path, Where(line_number, 1, "frame"),
                       "frame " + std::to_string(row.frame) + " is negative (frames are 0-based indices)");
    if (!parsed.table.rows.empty() && row.frame <= parsed.table.rows.back().frame)
      throw InputError(path, Where(line_number, 1, "frame"),
                       "frame " + std::to_string(row.frame) + " does not follow frame " +
                           std::to_string(parsed.table.rows.back().frame));
    const auto time = ParseDouble(Trim(fields[1]));
    if (!time) throw InputError(path, Where(line_number, 2, "time"), "'" + std::string(Trim(fields[1])) + "' is not a number");
    row.time = *time;
    for (size_t c = 2; c < fields.size(); ++c) {
      const std::string_view text = Trim(fields[c]);
      if (IsNanText(text)) {
        row.values.push_back(std::nan(""));
        continue;
      }
      const auto value = ParseDouble(text);
      if (!value)
        throw InputError(path, Where(line_number, c + 1, parsed.table.names[c - 2]),
                         "'" + std::string(text) + "' is not a finite number (NaN is empty or 'nan')");
      row.values.push_back(*value);
    }
    parsed.table.rows.push_back(std::move(row));
    parsed.row_end.push_back(pos);
  }
  return parsed;
}

std::string ReadAll(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "", "is a folder, not a CSV file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace

std::string FormatCsvValue(double value, int decimals) {
  if (std::isnan(value)) return "";
  if (!std::isfinite(value)) throw InvalidArgument("CSV value is infinite");
  char buffer[400];
  const auto result = decimals < 0 ? std::to_chars(buffer, buffer + sizeof buffer, value)
                                   : std::to_chars(buffer, buffer + sizeof buffer, value,
                                                   std::chars_format::fixed, decimals);
  std::string text(buffer, result.ptr);
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

double RoundAsWritten(double value, int decimals) {
  if (std::isnan(value)) return value;
  return *ParseDouble(FormatCsvValue(value, decimals));
}

std::string FrameCsvHeader(const std::vector<CsvColumn>& columns) {
  std::string header = "frame,time";
  for (const auto& c : columns) {
    header += ',';
    header += c.name;
  }
  return header;
}

FrameCsvWriter::FrameCsvWriter(const std::string& path, std::vector<CsvColumn> columns, Mode mode)
    : path_(path), columns_(std::move(columns)) {
  if (columns_.empty()) throw InvalidArgument(path + ": a frame table needs at least one value column");
  for (const auto& c : columns_) {
    if (c.name.empty() || c.name.find_first_of(",\"\r\n") != std::string::npos)
      throw InvalidArgument(path + ": column name '" + c.name + "' is empty or holds ',', '\"' or a line break");
  }
  std::error_code ec;
  const bool fresh = mode == Mode::kCreate || !std::filesystem::exists(path, ec) ||
                     std::filesystem::file_size(path, ec) == 0;
  if (!fresh) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    char last = 0;
    if (in && in.tellg() > 0 && in.seekg(-1, std::ios::end) && in.get(last) && last != '\n')
      throw InputError(path, "", "cannot append: the last line is incomplete (run PrepareFrameCsvResume first)");
  }
  out_.open(path, mode == Mode::kCreate ? std::ios::binary | std::ios::trunc : std::ios::binary | std::ios::app);
  if (!out_) throw InputError(path, "", "cannot open for writing");
  if (fresh) {
    out_ << FrameCsvHeader(columns_) << '\n';
    out_.flush();
    if (!out_) throw InputError(path, "", "cannot write header");
  }
}

void FrameCsvWriter::Write(int frame, double time, const std::vector<double>& values) {
  if (values.size() != columns_.size())
    throw InvalidArgument(path_ + ": frame " + std::to_string(frame) + ": " + std::to_string(values.size()) +
                          " values for " + std::to_string(columns_.size()) + " columns");
  if (last_frame_ && frame <= *last_frame_)
    throw InvalidArgument(path_ + ": frame " + std::to_string(frame) + " written after frame " +
                          std::to_string(*last_frame_));
  std::string line = std::to_string(frame);
  line += ',';
  line += FormatCsvValue(time, kTimeDecimals);
  for (size_t c = 0; c < values.size(); ++c) {
    line += ',';
    line += FormatCsvValue(values[c], columns_[c].decimals);
  }
  line += '\n';
  out_.write(line.data(), static_cast<std::streamsize>(line.size()));
  out_.flush();
  if (!out_) throw InputError(path_, "frame " + std::to_string(frame), "write failed (disk full?)");
  last_frame_ = frame;
}

std::vector<double> FrameCsvWriter::Rounded(const std::vector<double>& values) const {
  if (values.size() != columns_.size()) throw InvalidArgument(path_ + ": Rounded: wrong number of values");
  std::vector<double> out(values.size());
  for (size_t c = 0; c < values.size(); ++c) out[c] = RoundAsWritten(values[c], columns_[c].decimals);
  return out;
}

FrameTable ReadFrameCsv(const std::string& path) {
  Parsed parsed = Parse(path, ReadAll(path));
  if (parsed.header_end == 0) throw InputError(path, "line 1", "no complete header line");
  if (parsed.partial_last)
    throw InputError(path, Where(static_cast<int>(parsed.table.rows.size()) + 2, 0, ""),
                     "last line is truncated (no line end): an interrupted write");
  return std::move(parsed.table);
}

ResumePoint InspectFrameCsvResume(const std::string& path, const std::vector<CsvColumn>& columns,
                                  std::optional<int> keep_through) {
  ResumePoint point;
  std::error_code ec;
  const std::string header = FrameCsvHeader(columns);
  for (const auto& c : columns) point.table.names.push_back(c.name);
  if (!std::filesystem::exists(path, ec)) return point;
  const std::string content = ReadAll(path);
  if (content.find('\n') == std::string::npos) {
    if (header.compare(0, content.size(), content) != 0)
      throw InputError(path, "line 1", "not a frame table for these columns (no complete header)");
    point.dropped_partial_line = !content.empty();
    point.cut_to = 0;
    return point;
  }
  Parsed parsed = Parse(path, content);
  const std::string found = std::string(Trim(std::string_view(content).substr(0, parsed.header_end - 1)));
  if (found != header) {
    const auto& names = parsed.table.names;
    size_t c = 0;
    while (c < names.size() && c < columns.size() && names[c] == columns[c].name) ++c;
    std::string why = "header does not match this run's columns: ";
    if (c < names.size() && c < columns.size())
      why += "column " + std::to_string(c + 3) + " is '" + names[c] + "', expected '" + columns[c].name + "'";
    else
      why += std::to_string(names.size() + 2) + " columns, expected " + std::to_string(columns.size() + 2);
    throw InputError(path, "line 1", why);
  }
  size_t keep = parsed.table.rows.size();
  if (keep_through) {
    while (keep > 0 && parsed.table.rows[keep - 1].frame > *keep_through) --keep;
  }
  point.dropped_rows = static_cast<int>(parsed.table.rows.size() - keep);
  point.dropped_partial_line = parsed.partial_last;
  const size_t end = keep == 0 ? parsed.header_end : parsed.row_end[keep - 1];
  parsed.table.rows.resize(keep);
  point.table = std::move(parsed.table);
  if (keep > 0) point.last_frame = point.table.rows.back().frame;
  if (end != content.size()) point.cut_to = end;
  return point;
}

void CutForResume(const std::string& path, std::optional<std::uintmax_t> cut_to) {
  if (!cut_to) return;
  std::error_code ec;
  std::filesystem::resize_file(path, *cut_to, ec);
  if (ec) throw InputError(path, "", "cannot truncate: " + ec.message());
}

ResumePoint PrepareFrameCsvResume(const std::string& path, const std::vector<CsvColumn>& columns,
                                  std::optional<int> keep_through) {
  ResumePoint point = InspectFrameCsvResume(path, columns, keep_through);
  CutForResume(path, point.cut_to);
  return point;
}

}  // namespace ellitrack::io
