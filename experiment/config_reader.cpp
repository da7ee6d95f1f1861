// TOML experiment configs: parsing, validation against the schema, cross-field rules, --set
// overrides, with every problem reported as FILE:LINE:COL: key = value: message.
#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include "anchor/relaxations.h"
#include "config.h"
#include "config_schema.h"
#include "engine_rules.h"
#include "measured.h"
#include "model/engines.h"
#include "model/errors.h"
#include "model/grid.h"
#include "selfright/paper_config.h"

namespace selfright::experiment {

using namespace model;          // the template's parameters, the engine list, errors
using namespace anchor;         // the [anchor] settings and relaxations the rules read
using namespace bullet_anchor;  // [bullet], [mujoco]: their settings and what they refuse
using namespace mujoco_anchor;

namespace {

using namespace config_detail;

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

/// No key is longer than this; a longer typed one is no misspelling worth an edit distance (a
/// 20 MB key took 74 s).
constexpr std::size_t kLongestHintedKey = 128;

std::string Nearest(const std::string& key, const std::vector<std::string>& known) {
  // A known key that the typed one begins (a truncated name) is the best hint.
  for (const auto& k : known) {
    if (key.size() >= 3 && k.rfind(key, 0) == 0) return k;
  }
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& k : known) {
    const std::size_t d = EditDistance(key, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

/// " (did you mean OPEN+key+CLOSE?)" with the nearest known key, or a plain note for a key too
/// long to be a misspelling.
std::string DidYouMean(const std::string& key, const std::vector<std::string>& known,
                       const char* open = "", const char* close = "") {
  if (key.size() > kLongestHintedKey)
    return " (no key is longer than " + std::to_string(kLongestHintedKey) + " characters)";
  return std::string(" (did you mean ") + open + Nearest(key, known) + close + "?)";
}

std::string NodeText(const toml::node& n) {
  std::ostringstream os;
  if (const toml::array* arr = n.as_array()) {
    os << "[";
    for (std::size_t i = 0; i < arr->size(); ++i) os << (i ? ", " : "") << NodeText(*arr->get(i));
    os << "]";
  } else if (n.is_floating_point()) {
    os << FormatDouble(*n.value<double>());
  } else if (n.is_string()) {
    os << '"' << *n.value<std::string>() << '"';
  } else {
    n.visit([&](auto&& v) { os << v; });
  }
  std::string s = os.str();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

/// The source name of nodes parsed from --set overrides.
constexpr const char* kCommandLineSource = "<command line>";

/// Why `v` is not an allowed value of `k` ("" when it is): outside its range, or inside an open
/// bound by less than the round-off the results keep, so that it would read back as the bound
/// (a wing amplitude of 89.99999999999999 deg runs and is reported as 90).
std::string RangeProblem(const KeySpec& k, double v) {
  if (!k.range.Contains(v)) return "outside the allowed range (allowed: " + k.range.Text() + ")";
  const double echoed = k.scale != 1.0 ? TrimRoundOff(v) : v;
  if (!k.range.Contains(echoed)) {
    return "within round-off of its bound: it reads back as " + FormatDouble(echoed) +
           " (results keep " + std::to_string(kEchoDigits) +
           " significant digits), outside the allowed range (allowed: " + k.range.Text() + ")";
  }
  return "";
}

/// Collects problems against one source; nodes inserted from the command line have no source.
class Problems {
 public:
  Problems(std::string file, const ConfigOverrides& overrides) : file_(std::move(file)) {
    for (const auto& o : overrides) flags_[o.key] = o.flag;
  }
  void Add(const toml::source_region& where, std::string key, std::string value, std::string msg) {
    InputProblem p;
    if (where.begin.line == 0 || (where.path && *where.path == kCommandLineSource)) {
      p.file = "<command line>";
      if (auto it = flags_.find(key); it != flags_.end() && !it->second.empty())
        key = it->second + " (" + key + ")";
    } else {
      p.file = file_;
      p.line = static_cast<long>(where.begin.line);
      p.column = static_cast<long>(where.begin.column);
    }
    p.key = std::move(key);
    p.value = std::move(value);
    p.message = std::move(msg);
    list_.push_back(std::move(p));
  }
  void AddNoPlace(std::string key, std::string value, std::string msg) {
    InputProblem p{file_, 0, 0, std::move(key), std::move(value), std::move(msg)};
    list_.push_back(std::move(p));
  }
  /// A problem with a --set override itself (before it reaches the config's keys).
  void AddOverride(const std::string& key, std::string value, std::string msg) {
    auto it = flags_.find(key);
    const std::string flag = it != flags_.end() && !it->second.empty() ? it->second : "--set";
    InputProblem p{"<command line>", 0, 0, flag + " (" + key + ")", std::move(value),
                   std::move(msg)};
    list_.push_back(std::move(p));
  }
  bool empty() const { return list_.empty(); }
  std::size_t size() const { return list_.size(); }
  /// True when a problem was already reported for this table (cross-field rules skip it).
  bool HasProblemIn(const std::string& table) const {
    for (const auto& p : list_) {
      if (p.key.rfind(table + ".", 0) == 0 || p.key.find("(" + table + ".") != std::string::npos)
        return true;
    }
    return false;
  }
  void Sort() {
    std::stable_sort(list_.begin(), list_.end(), [](const InputProblem& a, const InputProblem& b) {
      return std::tie(a.file, a.line, a.column) < std::tie(b.file, b.line, b.column);
    });
  }
  std::vector<InputProblem> Take() { return std::move(list_); }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::map<std::string, std::string> flags_;
  std::vector<InputProblem> list_;
};

bool ReadNumber(const toml::node& n, double* out) {
  if (auto v = n.value<double>(); v && (n.is_floating_point() || n.is_integer())) {
    *out = *v;
    return true;
  }
  return false;
}

/// An axis value's range check; one problem when it fails (`where` a table: a range's value).
bool AxisValueInRange(const KeySpec& k, double v, const toml::node& where, Problems& probs) {
  const std::string why = RangeProblem(k, v);
  if (why.empty()) return true;
  const bool from_range = where.is_table();
  probs.Add(where.source(), k.Path(), from_range ? FormatDouble(v) : NodeText(where),
            std::string(from_range ? "a value of the range is " : "is ") + why);
  return false;
}

/// An axis written as a list of numbers: each in range, strictly increasing.
void ReadAxisList(const KeySpec& k, const toml::array& arr, const toml::node& n,
                  std::vector<double>& values, Problems& probs) {
  const std::string path = k.Path();
  if (arr.empty()) {
    probs.Add(n.source(), path, "[]",
              "empty list (allowed: a non-empty list of numbers, or {start, stop, step})");
    return;
  }
  for (const toml::node& e : arr) {
    double v = 0;
    if (!ReadNumber(e, &v)) {
      probs.Add(e.source(), path, NodeText(e),
                "not a number (allowed: numbers in " + k.range.Text() + ")");
      continue;
    }
    if (AxisValueInRange(k, v, e, probs)) values.push_back(v);
  }
  for (std::size_t i = 1; i < values.size(); ++i) {
    if (!(values[i] > values[i - 1])) {
      probs.Add(n.source(), path, NodeText(n), "values must be strictly increasing");
      break;
    }
  }
}

/// The start, stop and step of a range table, each a number; false (problems added) otherwise.
bool ReadRangeParts(const std::string& path, const toml::table& t, const toml::node& n,
                    double parts[3], Problems& probs) {
  bool ok = true;
  for (auto&& [key, val] : t) {
    const std::string kk(key.str());
    if (kk != "start" && kk != "stop" && kk != "step") {
      probs.Add(key.source(), path + "." + kk, NodeText(val),
                "unknown key (allowed: start, stop, step)");
      ok = false;
    }
  }
  const char* names[3] = {"start", "stop", "step"};
  for (int i = 0; i < 3; ++i) {
    const toml::node* pn = t.get(names[i]);
    if (!pn) {
      probs.Add(n.source(), path + "." + names[i], "",
                "missing (a range needs start, stop and step)");
      ok = false;
    } else if (!ReadNumber(*pn, &parts[i])) {
      probs.Add(pn->source(), path + "." + names[i], NodeText(*pn), "not a number");
      ok = false;
    }
  }
  return ok;
}

/// An axis written as {start, stop, step}: values from an integer count, each in range; false
/// when the range itself is wrong (no values).
bool ReadAxisRange(const KeySpec& k, const toml::table& t, const toml::node& n,
                   std::vector<double>& values, Problems& probs) {
  const std::string path = k.Path();
  double parts[3] = {0, 0, 0};
  if (!ReadRangeParts(path, t, n, parts, probs)) return false;
  const double start = parts[0], stop = parts[1], step = parts[2];
  if (!(step > 0)) {
    probs.Add(t.get("step")->source(), path + ".step", NodeText(*t.get("step")),
              "must be > 0 (allowed: (0, inf))");
    return false;
  }
  if (!(stop >= start)) {
    probs.Add(t.get("stop")->source(), path + ".stop", NodeText(*t.get("stop")),
              "must be >= start = " + FormatDouble(start));
    return false;
  }
  // Values come from an integer count (start + k * step), never a running sum.
  const double count_real = (stop - start) / step;
  const double count = std::round(count_real);
  if (std::abs(count_real - count) > 1e-9 * std::max(1.0, count)) {
    probs.Add(t.get("step")->source(), path + ".step", NodeText(*t.get("step")),
              "(stop - start) / step = " + FormatDouble(count_real) + " is not a whole number");
    return false;
  }
  if (count < 1 && stop > start) {
    probs.Add(t.get("step")->source(), path + ".step", NodeText(*t.get("step")),
              "is larger than stop - start = " + FormatDouble(stop - start) +
                  " (allowed: a step that fits at least once, or start = stop)");
    return false;
  }
  if (count > 1e6) {
    probs.Add(n.source(), path, NodeText(n), "more than 1e6 values on one axis");
    return false;
  }
  for (long i = 0; i <= static_cast<long>(count); ++i) {
    const double v = i == static_cast<long>(count) ? stop : start + static_cast<double>(i) * step;
    if (!AxisValueInRange(k, v, n, probs)) break;  // one message per range is enough
    values.push_back(v);
  }
  return true;
}

void ReadAxis(const KeySpec& k, const toml::node& n, ExperimentSpec& spec, Problems& probs) {
  std::vector<double> values;
  if (const toml::array* arr = n.as_array()) {
    ReadAxisList(k, *arr, n, values, probs);
    if (arr->empty()) return;
  } else if (const toml::table* t = n.as_table()) {
    if (!ReadAxisRange(k, *t, n, values, probs)) return;
  } else {
    probs.Add(n.source(), k.Path(), NodeText(n),
              "wrong type (allowed: a list of numbers, or {start, stop, step})");
    return;
  }
  for (double& v : values) v *= k.scale;
  k.axis(spec) = std::move(values);
}

/// A non-empty list of distinct names from `k.choices` (engines.run, engines.attempts); every
/// problem is reported and an empty result means "keep the default".
std::vector<std::string> ReadNameList(const KeySpec& k, const toml::node& n, Problems& probs) {
  std::string allowed;
  for (const auto& ch : k.choices) allowed += (allowed.empty() ? "" : ", ") + ("\"" + ch + "\"");
  const toml::array* arr = n.as_array();
  if (!arr || arr->empty()) {
    probs.Add(n.source(), k.Path(), NodeText(n),
              "expected a non-empty list (allowed: " + allowed + ")");
    return {};
  }
  std::vector<std::string> names;
  bool ok = true;
  for (const toml::node& e : *arr) {
    const std::string name = e.is_string() ? *e.value<std::string>() : "";
    if (std::find(k.choices.begin(), k.choices.end(), name) == k.choices.end()) {
      probs.Add(e.source(), k.Path(), NodeText(e), "unknown name (allowed: " + allowed + ")");
      ok = false;
    } else if (std::find(names.begin(), names.end(), name) != names.end()) {
      probs.Add(e.source(), k.Path(), NodeText(e), "listed twice");
      ok = false;
    } else {
      names.push_back(name);
    }
  }
  return ok ? names : std::vector<std::string>{};
}

void ReadDoubleKey(const KeySpec& k, const toml::node& n, ExperimentSpec& spec, Problems& probs) {
  double v = 0;
  if (!ReadNumber(n, &v)) {
    probs.Add(n.source(), k.Path(), NodeText(n),
              "wrong type: expected a number (allowed: " + k.range.Text() + ")");
    return;
  }
  if (const std::string why = RangeProblem(k, v); !why.empty()) {
    probs.Add(n.source(), k.Path(), NodeText(n), why);
    return;
  }
  k.num(spec) = v * k.scale;
}

void ReadIntKey(const KeySpec& k, const toml::node& n, ExperimentSpec& spec, Problems& probs) {
  const std::string path = k.Path();
  if (!n.is_integer()) {
    probs.Add(n.source(), path, NodeText(n),
              "wrong type: expected an integer (allowed: " + k.range.Text() + ")");
    return;
  }
  const double v = static_cast<double>(*n.value<int64_t>());
  if (k.name == "leg_first_direction" && v != 1 && v != -1) {
    probs.Add(n.source(), path, NodeText(n), "not an allowed value (allowed: 1 or -1)");
    return;
  }
  if (!k.range.Contains(v)) {
    probs.Add(n.source(), path, NodeText(n),
              "outside the allowed range (allowed: " + k.range.Text() + ")");
    return;
  }
  k.set_int(spec, static_cast<long>(v));
}

void ReadStringKey(const KeySpec& k, const toml::node& n, ExperimentSpec& spec, Problems& probs) {
  if (!n.is_string()) {
    probs.Add(n.source(), k.Path(), NodeText(n), "wrong type: expected a string");
    return;
  }
  const std::string v = *n.value<std::string>();
  if (!k.set_text(spec, v)) {
    std::string allowed;
    for (const auto& c : k.choices) allowed += (allowed.empty() ? "" : ", ") + ("\"" + c + "\"");
    if (allowed.empty())
      allowed = "1 to 64 of the characters A-Z a-z 0-9 . _ -, not first '.' or '-'";
    probs.Add(n.source(), k.Path(), NodeText(n), "not an allowed value (allowed: " + allowed + ")");
  }
}

/// The list keys: output.figure_formats, engines.variants, engines.attempts, engines.run.
void ReadListKey(const KeySpec& k, const toml::node& n, ExperimentSpec& spec, Problems& probs) {
  if (k.kind == Kind::kVariants) {
    // An empty list is allowed here: no variants, certainty from the anchors' agreement only.
    if (const toml::array* arr = n.as_array(); arr && arr->empty()) {
      spec.anchor_variants.clear();
      return;
    }
  }
  const std::vector<std::string> names = ReadNameList(k, n, probs);
  if (names.empty()) return;
  switch (k.kind) {
    case Kind::kFormats:
      if (std::find(names.begin(), names.end(), "svg") == names.end()) {
        probs.Add(n.source(), k.Path(), NodeText(n),
                  "must include \"svg\" (the PNG and PDF are made from it)");
        return;
      }
      spec.output.figure_formats = names;
      return;
    case Kind::kVariants:
      spec.anchor_variants = names;
      return;
    case Kind::kAttempts:
      spec.attempts.clear();
      for (const auto& name : names) {
        spec.attempts.push_back(*FindName(kAttemptNames, name));  // names checked by the schema
      }
      return;
    case Kind::kEngines:
      spec.engines.clear();
      for (const auto& name : names) {
        spec.engines.push_back(FindEngine(name)->engine);  // names checked by the schema
      }
      return;
    default:
      return;
  }
}

void ReadKey(const KeySpec& k, const toml::node& n, ExperimentSpec& spec, Problems& probs) {
  switch (k.kind) {
    case Kind::kDouble:
      ReadDoubleKey(k, n, spec, probs);
      return;
    case Kind::kInt:
      ReadIntKey(k, n, spec, probs);
      return;
    case Kind::kBool:
      if (!n.is_boolean()) {
        probs.Add(n.source(), k.Path(), NodeText(n), "wrong type: expected true or false");
        return;
      }
      k.flag(spec) = *n.value<bool>();
      return;
    case Kind::kString:
      ReadStringKey(k, n, spec, probs);
      return;
    case Kind::kAxis:
      ReadAxis(k, n, spec, probs);
      return;
    case Kind::kFormats:
    case Kind::kVariants:
    case Kind::kAttempts:
    case Kind::kEngines:
      ReadListKey(k, n, spec, probs);
      return;
  }
}

/// A swept key with named choices: each value one of the key's, listed once (the values are
/// the choices' indices); nullopt after a problem.
std::optional<GridSpec::Swept> SweptChoices(const KeySpec& key, const std::string& name,
                                            const std::string& path, const toml::array& values,
                                            Problems& probs) {
  GridSpec::Swept s{name, {}, {}};
  bool ok = true;
  std::string allowed;
  for (const auto& c : key.choices) allowed += (allowed.empty() ? "" : ", ") + ("\"" + c + "\"");
  for (const toml::node& e : values) {
    const std::optional<std::string> v = e.value<std::string>();
    if (!e.is_string() ||
        std::find(key.choices.begin(), key.choices.end(), *v) == key.choices.end()) {
      probs.Add(e.source(), path, NodeText(e),
                "not one of the key's choices (allowed: " + allowed + ")");
      ok = false;
      continue;
    }
    if (std::find(s.choices.begin(), s.choices.end(), *v) != s.choices.end()) {
      probs.Add(e.source(), path, NodeText(e), "listed twice (each value once)");
      ok = false;
      continue;
    }
    s.values.push_back(static_cast<double>(s.choices.size()));
    s.choices.push_back(*v);
  }
  if (!ok) return std::nullopt;
  return s;
}

/// A swept numeric key: each value in the key's range, strictly increasing; nullopt after a
/// problem.
std::optional<GridSpec::Swept> SweptNumbers(const KeySpec& key, const std::string& name,
                                            const std::string& path, const toml::array& values,
                                            Problems& probs) {
  GridSpec::Swept s{name, {}, {}};
  bool ok = true;
  for (const toml::node& e : values) {
    double v = 0;
    if (!ReadNumber(e, &v) || !key.range.Contains(v)) {
      probs.Add(e.source(), path, NodeText(e),
                "not a number in the key's range (allowed: " + key.range.Text() + ")");
      ok = false;
      continue;
    }
    if (!s.values.empty() && !(v > s.values.back())) {
      probs.Add(e.source(), path, NodeText(e), "values must be strictly increasing");
      ok = false;
    }
    s.values.push_back(v);
  }
  if (!ok) return std::nullopt;
  return s;
}

/// [grid.sweep]: "table.key" = [values...] for any numeric key outside [trial] and [grid].
void ReadSweep(const toml::node& n, ExperimentSpec& spec, Problems& probs) {
  const toml::table* t = n.as_table();
  if (!t) {
    probs.Add(n.source(), "grid.sweep", NodeText(n),
              "expected a table of \"table.key\" = [values] entries");
    return;
  }
  std::vector<std::string> sweepable;
  for (const KeySpec& k : Schema()) {
    if (IsSweepable(k)) sweepable.push_back(k.Path());
  }
  std::vector<std::pair<toml::source_index, GridSpec::Swept>> listed;
  for (auto&& [key, val] : *t) {
    const std::string name(key.str());
    const std::string path = "grid.sweep." + name;
    const KeySpec* ks = FindKey(name);
    if (ks && (ks->table == "trial" || ks->table == "grid")) {
      probs.Add(key.source(), path, NodeText(val),
                "wing amplitude, leg amplitude and phase are the grid's own axes: list "
                "their values in [grid] (allowed here: numeric keys of other tables)");
      continue;
    }
    if (!ks || !IsSweepable(*ks)) {
      probs.Add(key.source(), path, NodeText(val),
                "not a sweepable key: a numeric key, or a key with named choices, outside [trial] "
                "and [grid]" +
                    DidYouMean(name, sweepable));
      continue;
    }
    const toml::array* arr = val.as_array();
    if (!arr || arr->empty()) {
      probs.Add(val.source(), path, NodeText(val),
                ks->kind == Kind::kString ? "expected a non-empty list of strings"
                                          : "expected a non-empty list of numbers");
      continue;
    }
    std::optional<GridSpec::Swept> s = ks->kind == Kind::kString
                                           ? SweptChoices(*ks, name, path, *arr, probs)
                                           : SweptNumbers(*ks, name, path, *arr, probs);
    if (s) listed.emplace_back(key.source().begin.line, std::move(*s));
  }
  // TOML tables are unordered (toml++ sorts keys): keep the order in which the file lists them.
  std::stable_sort(listed.begin(), listed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [line, s] : listed) spec.grid.sweep.push_back(std::move(s));
}

/// The anchors' relaxations against each other and against the engines that build them.
void AnchorRelaxationChecks(
    const ExperimentSpec& spec, Problems& probs,
    const std::function<toml::source_region(const char*, const char*)>& where) {
  const AnchorSettings& an = spec.anchor;
  if (an.body_shape != AnchorBodyShape::kPoint && spec.robot.body_roll_inertia > 0) {
    probs.Add(where("anchor", "body_shape"), "anchor.body_shape",
              an.body_shape == AnchorBodyShape::kEllipse ? "ellipse" : "shell",
              "sets the anchors' body inertia itself, so robot.body_roll_inertia_kg_m2 must be 0 "
              "(it is " +
                  FormatDouble(spec.robot.body_roll_inertia) +
                  "; allowed: body_shape = \"point\")");
  }
  if (an.contact_model == AnchorContactModel::kChronoPaper &&
      (an.contact_youngs_modulus != kChronoYoungsModulus ||
       an.contact_poisson_ratio != kChronoPoissonRatio)) {
    probs.Add(where("anchor", "contact_youngs_modulus_pa"), "anchor.contact_youngs_modulus_pa",
              FormatDouble(an.contact_youngs_modulus) + " (Poisson " +
                  FormatDouble(an.contact_poisson_ratio) + ")",
              "contact_model = \"chrono_paper\" is the paper's 1e5 Pa and 0.1 (allowed: those "
              "values, or contact_model = \"hertz\" for others)");
  }
  const ContactSpring spring = AnchorContactSpring(spec.robot, an);
  if (spring.stiffness > 0 && an.max_penetration < 3.0 * spring.resting_penetration) {
    probs.Add(where("anchor", "max_penetration_m"), "anchor.max_penetration_m",
              FormatDouble(an.max_penetration),
              "the compliant contact rests " + FormatDouble(spring.resting_penetration) +
                  " m deep, so a fault threshold this low would end every trial (allowed: >= " +
                  FormatDouble(3.0 * spring.resting_penetration) + ", three times as deep)");
  }
  // What an engine that runs cannot build (model/engines.h: each engine's own rules).
  for (const EngineInfo& info : kEngines) {
    if (std::find(spec.engines.begin(), spec.engines.end(), info.engine) == spec.engines.end())
      continue;
    for (const EngineRefusal& r : RulesOf(info.engine).refusals(spec)) {
      probs.Add(where(r.table, r.key), std::string(r.table) + "." + r.key, r.value, r.reason);
    }
  }
}

void CrossFieldChecks(const toml::table& root, const ExperimentSpec& spec, Problems& probs);

/// analysis.kind = "validity": each [grid.sweep] key alone, each of its values with the others at
/// the config's own, must pass the rules that hold whatever engine runs (the template's); an
/// anchor that cannot build a value is left out of that key's runs, and the report says so.
void ValidityChecks(const toml::table& root, const ExperimentSpec& spec, Problems& probs,
                    const std::function<toml::source_region(const char*, const char*)>& where) {
  if (spec.grid.sweep.empty()) {
    probs.Add(where("analysis", "kind"), "analysis.kind", "validity",
              "sweeps each [grid.sweep] key alone, and none is listed (allowed: a [grid.sweep] "
              "table with the assumptions' keys and values)");
    return;
  }
  for (std::size_t i = 0; i < spec.grid.sweep.size(); ++i) {
    const ExperimentSpec one_key = ValiditySpec(spec, i);
    for (std::size_t j = 0; j < one_key.grid.sweep[0].values.size(); ++j) {
      ExperimentSpec one = SpecForCell(one_key, j * BaseCellCount(spec.grid));
      one.grid.sweep.clear();
      one.engines = {Engine::kTemplate};
      const std::size_t before = probs.size();
      CrossFieldChecks(root, one, probs);
      if (probs.size() > before) return;
    }
  }
}

bool RunsRepeated(const ExperimentSpec& spec) {
  return std::find(spec.attempts.begin(), spec.attempts.end(), Attempt::kRepeated) !=
         spec.attempts.end();
}

/// Repeated attempts: what they cannot be combined with, and noise that would be ignored.
void RepeatedChecks(const ExperimentSpec& spec, Problems& probs,
                    const std::function<toml::source_region(const char*, const char*)>& where) {
  const RepeatedSettings& r = spec.repeated;
  if (r.noise == PeriodNoise::kNone && r.wing_period_noise_sd > 0) {
    probs.Add(where("repeated", "wing_period_noise_sd_s"), "repeated.wing_period_noise_sd_s",
              FormatDouble(r.wing_period_noise_sd),
              "has no effect with repeated.noise = \"none\" (allowed: 0, or noise = \"normal\" "
              "or \"uniform\")");
  }
  if (RunsRepeated(spec) && spec.control.strategy != ControlStrategy::kNone) {
    probs.Add(where("engines", "attempts"), "engines.attempts", kRepeatedAttempt,
              "repeated attempts follow the paper's open-loop profiles, so control.strategy must "
              "be \"none\" (it is \"" +
                  std::string(NameIn(kControlStrategyNames, spec.control.strategy)) + "\")");
  }
  if (!spec.measured.file.empty() && !RunsRepeated(spec)) {
    probs.Add(where("measured", "file"), "measured.file", spec.measured.file,
              "measured trials are compared with repeated attempts (allowed: engines.attempts "
              "including \"repeated\", or no measured.file)");
  }
}

/// An anchor trial is one wing period (plus a ramp) of fixed steps, repeated attempts one per
/// cycle: refuse a step that would take more than anchor.max_steps, before anything runs.
void AnchorStepChecks(const ExperimentSpec& spec, Problems& probs,
                      const std::function<toml::source_region(const char*, const char*)>& where) {
  // Repeated cycles: each period at most four standard deviations long (a longer draw is rarer
  // than 1 in 15,000 of a normal, and impossible for a uniform one).
  const double cycles = RunsRepeated(spec) ? static_cast<double>(spec.repeated.attempts) : 1.0;
  const double anchor_duration = cycles * spec.actuation.wing_period +
                                 (cycles - 1.0) * 4.0 * spec.repeated.wing_period_noise_sd +
                                 spec.anchor.motor_ramp;
  for (const Engine eng : spec.engines) {
    const EngineInfo& info = InfoOf(eng);
    const EngineRules& rules = RulesOf(eng);
    if (!rules.time_step) continue;
    const double dt = rules.time_step(spec);
    const double steps = std::ceil(anchor_duration / dt);
    if (steps > static_cast<double>(spec.anchor.max_steps)) {
      probs.Add(
          where(info.name, "time_step_s"), std::string(info.name) + ".time_step_s",
          FormatDouble(dt),
          "a trial of " + FormatDouble(anchor_duration) + " s would take " + FormatDouble(steps) +
              " steps, more than anchor.max_steps = " + std::to_string(spec.anchor.max_steps) +
              " (allowed: >= " +
              FormatDouble(anchor_duration / static_cast<double>(spec.anchor.max_steps)) + " s)");
    }
  }
}

/// The grid's cell count against grid.max_cells (in floating point: a product of axis sizes can
/// pass 2^64); false, with the problem, when it is over.
bool CellCountCheck(const ExperimentSpec& spec, Problems& probs,
                    const std::function<toml::source_region(const char*, const char*)>& where) {
  // The cell count in floating point: a product of axis sizes can pass 2^64.
  double cells = static_cast<double>(BaseCellCount(spec.grid));
  if (spec.analysis.kind == AnalysisKind::kValidity) {
    // One key at a time: every key's values but its base, and the base once.
    double settings = 1;
    for (std::size_t i = 0; i < spec.grid.sweep.size(); ++i)
      settings += static_cast<double>(OneAtATime(spec, i).sweep.values.size() - 1);
    cells *= settings;
  } else {
    for (const auto& s : spec.grid.sweep) cells *= static_cast<double>(s.values.size());
  }
  if (cells > static_cast<double>(spec.grid.max_cells)) {
    probs.Add(where("grid", "max_cells"), "grid.max_cells", std::to_string(spec.grid.max_cells),
              "the grid has " + FormatDouble(cells) +
                  " cells, more than the cap (allowed: at most grid.max_cells; "
                  "raise it to run a larger grid)");
    return false;
  }
  return true;
}

void CrossFieldChecks(const toml::table& root, const ExperimentSpec& spec, Problems& probs) {
  auto where = [&](const char* table, const char* key) {
    if (auto t = root.get_as<toml::table>(table)) {
      if (const toml::node* n = t->get(key)) return n->source();
      return t->source();
    }
    return toml::source_region{};
  };
  if (probs.HasProblemIn("actuation") || probs.HasProblemIn("grid")) return;
  if (!CellCountCheck(spec, probs, where)) return;
  if (RunsRepeated(spec) && spec.analysis.kind != AnalysisKind::kSweep) {
    probs.Add(where("engines", "attempts"), "engines.attempts", kRepeatedAttempt,
              std::string("repeated attempts are a sweep's (allowed with analysis.kind = "
                          "\"sweep\"; it is \"") +
                  AnalysisKindName(spec.analysis.kind) + "\")");
    return;
  }
  if (spec.analysis.kind == AnalysisKind::kValidity) {
    ValidityChecks(root, spec, probs, where);
    return;
  }
  // Cross-field rules must hold for every swept setting: check each combination.
  std::size_t combos = 1;
  for (const auto& s : spec.grid.sweep) combos *= s.values.size();
  for (std::size_t i = 0; i < combos && i < 4096; ++i) {
    ExperimentSpec one = SpecForCell(spec, i * BaseCellCount(spec.grid));
    one.grid.sweep.clear();
    if (combos > 1) {
      const std::size_t before = probs.size();
      CrossFieldChecks(root, one, probs);
      if (probs.size() > before) return;
    }
  }
  if (combos > 1) return;
  const ActuationParams& a = spec.actuation;
  // Leg: a half period is one stroke and one hold (Fig. 2B), so the period must be 2 (s + h).
  const double leg_cycle = 2.0 * (a.leg_stroke_duration + a.leg_hold);
  if (std::abs(leg_cycle - a.leg_period) > 1e-9 * a.leg_period) {
    probs.Add(where("actuation", "leg_period_s"), "actuation.leg_period_s",
              FormatDouble(a.leg_period),
              "must equal 2 * (leg_stroke_duration_s + leg_hold_s) = " + FormatDouble(leg_cycle) +
                  " (a half period is one stroke then one hold)");
  }
  AnchorStepChecks(spec, probs, where);
  AnchorRelaxationChecks(spec, probs, where);
  RepeatedChecks(spec, probs, where);
  if (probs.HasProblemIn("trial") || probs.HasProblemIn("grid")) return;
  // Wing: opening + hold + closing at the largest amplitude used must fit in one wing period.
  double a_max = spec.point.wing_amplitude;
  for (double w : spec.grid.wing_amplitude) a_max = std::max(a_max, w);
  const double busy = a_max / a.wing_opening_speed + a.wing_hold + a_max / a.wing_closing_speed;
  if (busy > a.wing_period + 1e-12) {
    probs.Add(
        where("actuation", "wing_period_s"), "actuation.wing_period_s", FormatDouble(a.wing_period),
        "too short: opening + hold + closing at wing amplitude " + FormatDouble(RadToDeg(a_max)) +
            " deg takes " + FormatDouble(busy) + " s (allowed: >= " + FormatDouble(busy) + ")");
  }
}

ExperimentSpec Load(const toml::table& root, Problems& probs) {
  ExperimentSpec spec;
  const auto& schema = Schema();
  std::vector<std::string> known;
  std::set<std::string> tables;
  for (const auto& k : schema) {
    known.push_back(k.Path());
    tables.insert(k.table);
  }
  for (auto&& [tkey, tnode] : root) {
    const std::string tname(tkey.str());
    const toml::table* t = tnode.as_table();
    if (tname == "grid" && t && t->contains("sweep")) ReadSweep(*t->get("sweep"), spec, probs);
    if (!tables.count(tname) || !t) {
      std::vector<std::string> tl(tables.begin(), tables.end());
      probs.Add(tkey.source(), tname, t ? "" : NodeText(tnode),
                std::string(t ? "unknown table" : "unknown top-level key") +
                    DidYouMean(tname, tl, "[", "]"));
      continue;
    }
    for (auto&& [key, val] : *t) {
      const std::string path = tname + "." + std::string(key.str());
      if (path == "grid.sweep") continue;  // read above
      auto it = std::find_if(schema.begin(), schema.end(),
                             [&](const KeySpec& k) { return k.Path() == path; });
      if (it == schema.end()) {
        probs.Add(key.source(), path, NodeText(val), "unknown key" + DidYouMean(path, known));
        continue;
      }
      ReadKey(*it, val, spec, probs);
    }
  }
  CrossFieldChecks(root, spec, probs);
  return spec;
}

/// The name overrides' nodes carry as their source, so problems name the command line.
constexpr const char* kCommandLine = kCommandLineSource;

/// Copies `from` into `into`, tables merged key by key, values replaced.
void MergeInto(toml::table& into, const toml::table& from) {
  for (auto&& [k, v] : from) {
    if (const toml::table* sub = v.as_table()) {
      toml::table* have = into.get_as<toml::table>(k.str());
      if (have) {
        MergeInto(*have, *sub);
        continue;
      }
    }
    into.insert_or_assign(k, v);
  }
}

/// Applies `--set KEY=VALUE` overrides: KEY is a TOML key path (a quoted part may hold dots, as
/// in grid.sweep."robot.friction_coefficient"), VALUE a TOML value, else taken as a string.
void ApplyOverrides(toml::table& root, const ConfigOverrides& overrides, Problems& probs) {
  for (const auto& [path, text, flag] : overrides) {
    (void)flag;
    // One line each: a newline would let the text carry further keys or tables.
    if (path.find_first_of("\r\n") != std::string::npos ||
        text.find_first_of("\r\n") != std::string::npos) {
      probs.AddOverride(path, "",
                        "an override is one line (allowed: TABLE.KEY=VALUE without line breaks)");
      continue;
    }
    toml::table parsed;
    bool ok = false;
    try {
      parsed = toml::parse(path + " = " + text, std::string_view(kCommandLine));
      ok = true;
    } catch (const toml::parse_error&) {
    }
    if (!ok) {
      // Not a TOML value: the text as a string (so --set template.integrator=paper_euler works).
      std::string quoted = "'";
      if (text.find('\'') == std::string::npos) {
        quoted += text + "'";
        try {
          parsed = toml::parse(path + " = " + quoted, std::string_view(kCommandLine));
          ok = true;
        } catch (const toml::parse_error&) {
        }
      }
    }
    if (!ok) {
      probs.AddOverride(path, text,
                        "not a TOML key path = value (e.g. grid.phase=[0.5] or "
                        "'grid.sweep.\"robot.friction_coefficient\"=[0.6, 1.0]')");
      continue;
    }
    const auto head = parsed.begin();
    if (parsed.size() != 1 || !head->second.is_table()) {
      probs.AddOverride(path, text,
                        "an override names a key inside a table (allowed: TABLE.KEY=VALUE)");
      continue;
    }
    const std::string table(head->first.str());
    if (root.contains(table) && !root.get_as<toml::table>(table)) {
      probs.AddOverride(path, text, "cannot override: [" + table + "] is not a table");
      continue;
    }
    MergeInto(root, parsed);
  }
}

ExperimentSpec LoadTable(toml::table root, const std::string& source,
                         const ConfigOverrides& overrides) {
  Problems probs(source, overrides);
  ApplyOverrides(root, overrides, probs);
  ExperimentSpec spec = Load(root, probs);
  if (!probs.empty()) {
    probs.Sort();
    throw InputError(probs.Take());
  }
  if (!spec.measured.file.empty()) {
    // Relative to the config file's folder; a config without a file (embedded, Python text, the
    // command line) reads it from the working folder.
    std::filesystem::path p(spec.measured.file);
    if (p.is_relative() && !source.empty() && source.front() != '<')
      p = std::filesystem::path(source).parent_path() / p;
    spec.measured.path = p.lexically_normal().string();
    spec.measured.attempts = ReadMeasuredFile(spec.measured.path, spec.measured.path);
  }
  return spec;
}

}  // namespace

ExperimentSpec LoadConfigText(const std::string& text, const std::string& source_name,
                              const ConfigOverrides& overrides) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    InputProblem p{source_name,
                   static_cast<long>(e.source().begin.line),
                   static_cast<long>(e.source().begin.column),
                   "",
                   "",
                   "TOML syntax error: " + std::string(e.description())};
    throw InputError({p});
  }
  return LoadTable(std::move(root), source_name, overrides);
}

ConfigOverride ParseSetOverride(const std::string& s) {
  const std::size_t eq = s.find('=');
  const std::string key = s.substr(0, eq);
  if (eq == std::string::npos || key.find('.') == std::string::npos || key.front() == '.' ||
      key.back() == '.') {
    throw InputError({InputProblem{
        "<command line>", 0, 0, "--set", s,
        "not TABLE.KEY=VALUE (e.g. --set grid.phase=[0.5] or --set trial.phase=0.25)"}});
  }
  return {key, s.substr(eq + 1), "--set"};
}

ExperimentSpec LoadConfigFile(const std::string& path, const ConfigOverrides& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError({InputProblem{path, 0, 0, "", "",
                                   "is a directory, not a config file (give one .toml file)"}});
  }
  // Only a regular file: opening a FIFO blocks until a writer comes, and a device (/dev/zero)
  // never ends.
  const auto st = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    throw InputError(
        {InputProblem{path, 0, 0, "", "",
                      "is not a regular file (a FIFO, device or socket; give one .toml file)"}});
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError({InputProblem{path, 0, 0, "", "", "cannot open the config file"}});
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return LoadConfigText(ss.str(), path, overrides);
}

std::string TomlppVersion() {
  return std::to_string(TOML_LIB_MAJOR) + "." + std::to_string(TOML_LIB_MINOR) + "." +
         std::to_string(TOML_LIB_PATCH);
}

const char* PaperConfigText() { return kPaperConfigToml; }

ExperimentSpec LoadPaperConfig(const ConfigOverrides& overrides) {
  return LoadConfigText(kPaperConfigToml, "<embedded paper.toml>", overrides);
}

}  // namespace selfright::experiment
