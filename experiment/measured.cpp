// Measured trials: the strict reader of a trials.csv.
#include "measured.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "model/errors.h"
#include "model/number_format.h"

namespace selfright::experiment {

namespace {

using model::InputProblem;

/// Fields of one CSV line; a field in double quotes may hold commas ("" is a quote).
std::vector<std::string> Fields(const std::string& line, bool& ok) {
  std::vector<std::string> out{""};
  bool quoted = false;
  ok = true;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"' && out.back().empty()) {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  ok = !quoted;
  return out;
}

/// A finite number filling the whole field, or false.
bool Number(const std::string& s, double& v) {
  if (s.empty() || s.size() > 64) return false;
  std::istringstream is(s);
  is >> v;
  return is && is.peek() == std::char_traits<char>::eof() && std::isfinite(v);
}

constexpr std::size_t kMaxProblems = 20;

}  // namespace

const std::vector<std::string>& MeasuredColumns() {
  static const std::vector<std::string> kColumns{
      "wing_amplitude_deg", "leg_amplitude_deg", "trial", "attempt", "outcome", "phase"};
  return kColumns;
}

namespace {

/// The reader's state: the header's columns, the rows so far and every problem (the first 20).
class MeasuredReader {
 public:
  explicit MeasuredReader(std::string shown) : shown_(std::move(shown)) {}
  /// One line of the file, 1-based `n`; false once the header is refused (nothing more to read).
  bool Line(long n, std::string line);
  /// The checks across rows, then the rows or the problems.
  std::vector<MeasuredAttempt> Finish(long lines);

 private:
  void Bad(long line, long col, const std::string& key, const std::string& value,
           const std::string& why) {
    if (probs_.size() < kMaxProblems)
      probs_.push_back(InputProblem{shown_, line, col, key, value, why});
  }
  bool Header(long n, const std::vector<std::string>& f);
  void Row(long n, const std::vector<std::string>& f);
  void AttemptOrder();

  std::string shown_;
  std::vector<InputProblem> probs_;
  std::map<std::string, long> col_;  // column name -> 0-based index
  std::size_t width_ = 0;
  std::vector<MeasuredAttempt> rows_;
};

bool MeasuredReader::Line(long n, std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (!line.empty() && line.front() == '#') return true;  // a comment: where the data came from
  bool ok = true;
  const std::vector<std::string> f = Fields(line, ok);
  if (width_ == 0) return Header(n, f);
  if (line.empty()) return true;
  if (!ok || f.size() != width_) {
    Bad(n, 0, "", line.size() > 60 ? line.substr(0, 60) + "..." : line,
        !ok ? "an unclosed quote"
            : "has " + std::to_string(f.size()) + " fields, the header " + std::to_string(width_));
    return true;
  }
  Row(n, f);
  return true;
}

bool MeasuredReader::Header(long n, const std::vector<std::string>& f) {
  width_ = f.size();
  const std::vector<std::string>& known = MeasuredColumns();
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (std::find(known.begin(), known.end(), f[i]) == known.end())
      Bad(n, static_cast<long>(i) + 1, f[i], "",
          "unknown column (allowed: wing_amplitude_deg, leg_amplitude_deg, trial, attempt, "
          "outcome, phase)");
    else if (col_.count(f[i]))
      Bad(n, static_cast<long>(i) + 1, f[i], "", "column given twice");
    col_[f[i]] = static_cast<long>(i);
  }
  for (const std::string& c : known) {
    if (c != "phase" && !col_.count(c)) Bad(n, 0, c, "", "required column missing");
  }
  return probs_.empty();
}

void MeasuredReader::Row(long n, const std::vector<std::string>& f) {
  MeasuredAttempt a;
  a.line = n;
  const auto field = [&](const char* c) -> const std::string& {
    return f[static_cast<std::size_t>(col_.at(c))];
  };
  const auto check = [&](const char* c, bool fine, const std::string& allowed) {
    if (!fine) Bad(n, col_.at(c) + 1, c, field(c), allowed);
  };
  check("wing_amplitude_deg",
        Number(field("wing_amplitude_deg"), a.wing_amplitude_deg) && a.wing_amplitude_deg > 0 &&
            a.wing_amplitude_deg < 90,
        "not a wing amplitude (allowed: a number in (0, 90))");
  check("leg_amplitude_deg",
        Number(field("leg_amplitude_deg"), a.leg_amplitude_deg) && a.leg_amplitude_deg >= 0 &&
            a.leg_amplitude_deg < 180,
        "not a leg amplitude (allowed: a number in [0, 180))");
  if (col_.count("phase") && !field("phase").empty())
    check("phase", Number(field("phase"), a.phase) && a.phase >= 0 && a.phase < 1,
          "not a phase (allowed: a number in [0, 1), or empty when not controlled)");
  a.trial = field("trial");
  check("trial", !a.trial.empty(), "empty (allowed: any label)");
  double att = 0;
  check("attempt",
        Number(field("attempt"), att) && att >= 1 && att <= 1000 && att == std::floor(att),
        "not an attempt number (allowed: an integer in [1, 1000])");
  a.attempt = static_cast<long>(att);
  const std::string& o = field("outcome");
  check("outcome", o == "success" || o == "failure",
        "not an outcome (allowed: success or failure)");
  a.righted = o == "success";
  rows_.push_back(a);
}

void MeasuredReader::AttemptOrder() {
  // Within a trial: attempts 1, 2, ... in order, nothing after a success.
  std::map<std::tuple<double, double, double, std::string>, const MeasuredAttempt*> last;
  for (const MeasuredAttempt& a : rows_) {
    const auto key = std::make_tuple(a.wing_amplitude_deg, a.leg_amplitude_deg, a.phase, a.trial);
    const auto it = last.find(key);
    const long want = it == last.end() ? 1 : it->second->attempt + 1;
    const long c = col_.at("attempt") + 1;
    if (it != last.end() && it->second->righted)
      Bad(a.line, c, "attempt", std::to_string(a.attempt),
          "trial '" + a.trial + "' already succeeded at attempt " +
              std::to_string(it->second->attempt) + " (line " + std::to_string(it->second->line) +
              "): a righted robot makes no more attempts");
    else if (a.attempt != want)
      Bad(a.line, c, "attempt", std::to_string(a.attempt),
          "trial '" + a.trial + "' expects attempt " + std::to_string(want) +
              " here (attempts are numbered 1, 2, ... in order)");
    last[key] = &a;
  }
}

std::vector<MeasuredAttempt> MeasuredReader::Finish(long lines) {
  if (width_ == 0) Bad(0, 0, "", "", "no header (allowed: a header and one row per attempt)");
  if (probs_.empty()) {
    AttemptOrder();
    if (rows_.empty()) Bad(lines, 0, "", "", "no rows (allowed: one row per attempt)");
  }
  if (!probs_.empty()) throw model::InputError(probs_);
  return rows_;
}

}  // namespace

std::vector<MeasuredAttempt> ParseMeasured(const std::string& text, const std::string& shown) {
  MeasuredReader reader(shown);
  std::istringstream in(text);
  std::string line;
  long n = 0;
  while (std::getline(in, line)) {
    if (!reader.Line(++n, line)) break;
  }
  return reader.Finish(n);
}

std::vector<MeasuredAttempt> ReadMeasuredFile(const std::string& path, const std::string& shown) {
  // Only a regular file, and not a huge one: a FIFO blocks until a writer comes and a device
  // (/dev/zero) never ends.
  constexpr std::uintmax_t kMaxBytes = 256u << 20;  // a million attempts take about 30 MB
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(st) &&
      (!std::filesystem::is_regular_file(st) || std::filesystem::file_size(path, ec) > kMaxBytes)) {
    throw model::InputError({InputProblem{
        shown, 0, 0, "measured.file", path,
        "not a regular file of at most 256 MiB (allowed: a trials.csv, docs/measured.md)"}});
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw model::InputError(
        {InputProblem{shown, 0, 0, "measured.file", path, "cannot open the measured trials"}});
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseMeasured(ss.str(), shown);
}

}  // namespace selfright::experiment
