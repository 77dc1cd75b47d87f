#include "core/error.h"

namespace ellitrack {

// "<file>: <field>: <what>" on one line: line breaks inside `what` (a
// library's multi-line report, e.g. OpenImageIO's or a YAML parser's) become
// "; ", trailing ones are dropped.
static std::string JoinFileField(const std::string& file, const std::string& field,
                                 const std::string& what) {
  std::string msg = file;
  if (!field.empty()) msg.append(": ").append(field);
  msg.append(": ");
  std::string text = what;
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\r') continue;
    if (text[i] == '\n') msg.append("; ");
    else msg.push_back(text[i]);
  }
  return msg;
}

InputError::InputError(const std::string& file, const std::string& field, const std::string& what)
    : Error(JoinFileField(file, field, what)) {}

}  // namespace ellitrack
