// Formatting of input problems.
#include "errors.h"

namespace selfright::model {

std::string InputProblem::Format() const {
  std::string out = file;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  out += ": ";
  if (!key.empty()) {
    out += key;
    if (!value.empty()) out += " = " + value;
    out += ": ";
  }
  out += message;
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
