// Formatting of input problems.
#include "errors.h"

namespace selfright::model {

namespace {

/// Longest key or value an error line echoes; a longer one is cut, with its length said (a 20 MB
/// key must not be written back whole).
constexpr std::size_t kEchoMax = 80;

/// A field made safe for one line of a terminal or log: control bytes (newlines, ESC, BEL, NUL)
/// written as escapes, and cut at `max` characters.
std::string OneLine(const std::string& s, std::size_t max) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (out.size() >= max) {
      out += "... (" + std::to_string(s.size()) + " characters)";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else if (c == '\t')
      out += "\\t";
    else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

}  // namespace

std::string InputProblem::Format() const {
  const std::string k = OneLine(key, kEchoMax), v = OneLine(value, kEchoMax);
  std::string out = OneLine(file, 4 * kEchoMax);
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  out += ": ";
  if (!k.empty()) {
    out += k;
    if (!v.empty()) out += " = " + v;
    out += ": ";
  }
  out += OneLine(message, 16 * kEchoMax);
  return out;
}

static std::string JoinProblems(const std::vector<InputProblem>& problems) {
  std::string out;
  for (const auto& p : problems) {
    if (!out.empty()) out += "\n";
    out += p.Format();
  }
  return out;
}

InputError::InputError(std::vector<InputProblem> problems)
    : std::runtime_error(JoinProblems(problems)), problems_(std::move(problems)) {}

}  // namespace selfright::model
