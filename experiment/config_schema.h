// The config schema: one table of every key (name, table, type, range, unit scale, accessors
// into ExperimentSpec), read by the TOML reader (config_reader.cpp), the formatter
// (config_format.cpp) and the cell specs (config_cells.cpp). Internal to the model target.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "config.h"
#include "experiment/spec.h"

namespace selfright::experiment::config_detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

enum class Kind { kDouble, kInt, kBool, kString, kAxis, kEngines, kAttempts, kVariants, kFormats };

/// A numeric range with open or closed ends, printed in messages as e.g. "(0, 90)".
struct Range {
  double lo = -kInf, hi = kInf;
  bool lo_closed = true, hi_closed = true;
  bool Contains(double v) const {
    if (std::isnan(v)) return false;
    const bool ok_lo = lo_closed ? v >= lo : v > lo;
    const bool ok_hi = hi_closed ? v <= hi : v < hi;
    return ok_lo && ok_hi;
  }
  std::string Text() const {
    std::string s = lo_closed ? "[" : "(";
    s += std::isfinite(lo) ? model::FormatDouble(lo) : "-inf";
    s += ", ";
    s += std::isfinite(hi) ? model::FormatDouble(hi) : "inf";
    s += hi_closed ? "]" : ")";
    return s;
  }
};

inline Range Open(double lo, double hi) { return {lo, hi, false, false}; }
inline Range Closed(double lo, double hi) { return {lo, hi, true, true}; }
inline Range ClosedOpen(double lo, double hi) { return {lo, hi, true, false}; }
inline Range OpenClosed(double lo, double hi) { return {lo, hi, false, true}; }

/// One config key: where it lives, its type, range, unit scale (file value * scale = SI) and
/// accessors into the spec.
struct KeySpec {
  std::string table;
  std::string name;
  Kind kind;
  Range range;
  double scale = 1.0;
  std::vector<std::string> choices;  ///< for kString
  std::function<double&(ExperimentSpec&)> num;
  std::function<std::vector<double>&(ExperimentSpec&)> axis;
  std::function<std::string(const ExperimentSpec&)> get_text;
  std::function<bool(ExperimentSpec&, const std::string&)> set_text;
  std::function<bool&(ExperimentSpec&)> flag;
  std::function<long(const ExperimentSpec&)> get_int;  ///< for kInt
  std::function<void(ExperimentSpec&, long)> set_int;  ///< for kInt
  std::string reason;  ///< why the range is what it is (printed by `selfright check`)
  std::string Path() const { return table + "." + name; }
};

/// Longest experiment.name: it is part of the output folder's name.
constexpr std::size_t kMaxExperimentNameLength = 64;
/// experiment.name: 1-64 of [A-Za-z0-9._-], not starting with '.' or '-'.
bool IsExperimentName(const std::string& v);

/// Every key, in the order the effective config lists them.
const std::vector<KeySpec>& Schema();
/// The key of a dotted path, or nullptr.
const KeySpec* FindKey(const std::string& path);
/// Keys [grid.sweep] may vary: numbers, and strings with named choices, outside [trial], [grid]
/// and [analysis].
bool IsSweepable(const KeySpec& k);

}  // namespace selfright::experiment::config_detail
