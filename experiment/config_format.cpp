// The effective config as TOML text (every key, defaults filled in), its hash, and the names of
// the enum-valued settings.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include "config.h"
#include "config_schema.h"
#include "model/engines.h"

namespace selfright::experiment {

using namespace model;          // the template's parameters, the engine list, errors
using namespace anchor;         // the [anchor] settings and relaxations the rules read
using namespace bullet_anchor;  // [bullet], [mujoco]: their settings and what they refuse
using namespace mujoco_anchor;

using namespace config_detail;

namespace {

/// What a key accepts, as `selfright check --ranges` and the reference print it.
std::string AllowedText(const KeySpec& k) {
  std::string allowed;
  switch (k.kind) {
    case Kind::kDouble:
    case Kind::kInt:
      allowed = k.range.Text() + (k.kind == Kind::kInt ? ", an integer" : "");
      break;
    case Kind::kAxis:
      allowed = "values in " + k.range.Text() + ": a list, or {start, stop, step}";
      break;
    case Kind::kBool:
      allowed = "true or false";
      break;
    case Kind::kString:
      if (k.choices.empty()) allowed = "text";
      for (const auto& c : k.choices) allowed += (allowed.empty() ? "\"" : ", \"") + c + "\"";
      break;
    default:
      for (const auto& c : k.choices)
        allowed += (allowed.empty() ? "list of \"" : ", \"") + c + "\"";
      if (allowed.empty()) allowed = "a list";
      break;
  }
  return allowed;
}

/// A list of names as a TOML array of strings.
template <typename T, typename Name>
std::string NameList(const std::vector<T>& items, Name name) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", \"" : "\"") + name(items[i]) + "\"";
  return s + "]";
}

/// A key's value in `spec` as TOML text, in the file's units.
std::string ValueText(const KeySpec& k, ExperimentSpec& spec) {
  const auto same = [](const std::string& v) { return v; };
  switch (k.kind) {
    case Kind::kDouble: {
      double v = k.num(spec) / k.scale;
      // Degrees round-trip through the scale; print the value as the file gave it.
      if (k.scale != 1.0) v = TrimRoundOff(v);
      return FormatDouble(v);
    }
    case Kind::kInt:
      return std::to_string(k.get_int(spec));
    case Kind::kBool:
      return k.flag(spec) ? "true" : "false";
    case Kind::kString:
      return "\"" + k.get_text(spec) + "\"";
    case Kind::kAxis: {
      std::string s = "[";
      const auto& vals = k.axis(spec);
      for (std::size_t i = 0; i < vals.size(); ++i) {
        double v = vals[i] / k.scale;
        if (k.scale != 1.0) v = TrimRoundOff(v);
        s += (i ? ", " : "") + FormatDouble(v);
      }
      return s + "]";
    }
    case Kind::kEngines:
      return NameList(spec.engines, [](Engine e) { return std::string(EngineName(e)); });
    case Kind::kAttempts:
      return NameList(spec.attempts, [](Attempt a) { return std::string(Name(a)); });
    case Kind::kFormats:
      return NameList(spec.output.figure_formats, same);
    case Kind::kVariants:
      return NameList(spec.anchor_variants, same);
  }
  return "";
}

/// Markdown table cell text: pipes escaped.
std::string Cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

std::string FormatKeyRanges() {
  std::ostringstream os;
  os << "# Every config key: what it accepts (file units: SI, degrees in _deg keys) and why.\n";
  std::string table;
  for (const KeySpec& k : Schema()) {
    if (k.table != table) {
      table = k.table;
      os << "\n[" << table << "]\n";
    }
    os << k.name << ": " << AllowedText(k);
    if (!k.reason.empty()) os << "  # " << k.reason;
    os << "\n";
  }
  return os.str();
}

std::string FormatReference(const ExperimentSpec& defaults_in) {
  ExperimentSpec defaults = defaults_in;
  std::ostringstream os;
  os << "# Reference: every setting\n\n"
        "Every key an experiment file (or `--set TABLE.KEY=VALUE`) takes: its default (the "
        "embedded `configs/paper.toml`, the experiment `selfright run` runs without a config), "
        "what it accepts and why. SI units inside; degrees only in keys ending in `_deg`. "
        "Generated from the config schema by `selfright check --reference > docs/reference.md`; "
        "the test `docs.reference_is_current` fails when this page and the code differ. What the "
        "settings do to the results is in docs/template.md, docs/anchor.md and docs/compare.md; "
        "`[grid.sweep]` (any numeric key, or a key with named choices, swept) in "
        "docs/compare.md.\n";
  std::string table;
  for (const KeySpec& k : Schema()) {
    if (k.table != table) {
      table = k.table;
      os << "\n## [" << table
         << "]\n\n| key | default | allowed | why |\n| --- | --- | --- | --- |\n";
    }
    os << "| `" << k.name << "` | `" << Cell(ValueText(k, defaults)) << "` | "
       << Cell(AllowedText(k)) << " | " << Cell(k.reason) << " |\n";
  }
  return os.str();
}

std::string FormatEffectiveConfig(const ExperimentSpec& spec_in) {
  ExperimentSpec spec = spec_in;
  std::ostringstream os;
  os << "# selfright effective config: every key, defaults filled in. SI units except _deg keys.\n";
  std::string table;
  for (const KeySpec& k : Schema()) {
    if (k.table != table) {
      table = k.table;
      os << (os.tellp() > 0 ? "\n" : "") << "[" << table << "]\n";
    }
    os << k.name << " = " << ValueText(k, spec) << "\n";
  }
  if (!spec.grid.sweep.empty()) {
    os << "\n[grid.sweep]\n";
    for (const auto& s : spec.grid.sweep) {
      os << "\"" << s.key << "\" = [";
      for (std::size_t i = 0; i < s.values.size(); ++i) {
        os << (i ? ", " : "")
           << (s.choices.empty() ? FormatDouble(s.values[i]) : "\"" + s.choices[i] + "\"");
      }
      os << "]\n";
    }
  }
  return os.str();
}

std::string ConfigHash(const ExperimentSpec& spec) {
  const std::string text = FormatEffectiveConfig(spec);
  std::uint64_t h = 1469598103934665603ULL;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace selfright::experiment
