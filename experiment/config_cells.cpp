// Cell specs: the experiment as it applies to one cell of a [grid.sweep].
#include <algorithm>
#include <cmath>

#include "config.h"
#include "config_schema.h"
#include "model/errors.h"
#include "model/grid.h"

namespace selfright::experiment {

using namespace model;          // the template's parameters, the engine list, errors
using namespace anchor;         // the [anchor] settings and relaxations the rules read
using namespace bullet_anchor;  // [bullet], [mujoco]: their settings and what they refuse
using namespace mujoco_anchor;

using namespace config_detail;

ExperimentSpec SpecForCell(const ExperimentSpec& spec, std::size_t cell) {
  ExperimentSpec e = spec;
  if (spec.grid.sweep.empty()) return e;
  const std::vector<double> v = CellSweepValues(spec.grid, cell);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const GridSpec::Swept& sw = spec.grid.sweep[i];
    const KeySpec* k = FindKey(sw.key);
    SELFRIGHT_DEMAND(k != nullptr && IsSweepable(*k));
    if (k->kind == Kind::kString) {
      const bool set = k->set_text(e, sw.choices.at(static_cast<std::size_t>(v[i])));
      SELFRIGHT_DEMAND(set);
    } else {
      k->num(e) = v[i] * k->scale;
    }
  }
  return e;
}

void SetKeyText(ExperimentSpec& spec, const std::string& key, const std::string& text) {
  const KeySpec* k = FindKey(key);
  SELFRIGHT_DEMAND(k != nullptr && IsSweepable(*k));
  if (k->kind == Kind::kString) {
    const bool set = k->set_text(spec, text);
    SELFRIGHT_DEMAND(set);
    return;
  }
  const double v = std::stod(text);
  SELFRIGHT_DEMAND(k->range.Contains(v));
  k->num(spec) = v * k->scale;
}

OneKey OneAtATime(const ExperimentSpec& spec, std::size_t i) {
  OneKey one{spec.grid.sweep.at(i), 0};
  GridSpec::Swept& sw = one.sweep;
  const KeySpec* k = FindKey(sw.key);
  SELFRIGHT_DEMAND(k != nullptr && IsSweepable(*k));
  ExperimentSpec copy = spec;
  if (k->kind == Kind::kString) {
    // Choices are swept in the order written; the base is added after them when missing.
    const std::string text = k->get_text(copy);
    if (std::find(sw.choices.begin(), sw.choices.end(), text) == sw.choices.end()) {
      sw.choices.push_back(text);
      sw.values.push_back(static_cast<double>(sw.choices.size() - 1));
    }
    const auto at = std::find(sw.choices.begin(), sw.choices.end(), text) - sw.choices.begin();
    one.base = static_cast<std::size_t>(
        std::find(sw.values.begin(), sw.values.end(), static_cast<double>(at)) - sw.values.begin());
    return one;
  }
  // A listed value within a part in 1e12 of the base (a degree key's round trip through radians
  // may differ in the last bit) is the base, as written; else the base joins the list in order.
  const double base = k->num(copy) / k->scale;
  for (std::size_t j = 0; j < sw.values.size(); ++j) {
    const double v = sw.values[j];
    const bool finite = std::isfinite(v) && std::isfinite(base);
    if (v == base ||
        (finite && std::abs(v - base) <= 1e-12 * std::max(std::abs(v), std::abs(base)))) {
      one.base = j;
      return one;
    }
  }
  const auto at = std::upper_bound(sw.values.begin(), sw.values.end(), base);
  one.base = static_cast<std::size_t>(at - sw.values.begin());
  sw.values.insert(at, base);
  return one;
}

ExperimentSpec ValiditySpec(const ExperimentSpec& spec, std::size_t i) {
  ExperimentSpec e = spec;
  e.grid.sweep = {OneAtATime(spec, i).sweep};
  e.analysis.kind = AnalysisKind::kSweep;
  return e;
}

std::string CellSetting(const ExperimentSpec& spec, std::size_t cell) {
  if (spec.grid.sweep.empty()) return "";
  const std::vector<double> v = CellSweepValues(spec.grid, cell);
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const GridSpec::Swept& sw = spec.grid.sweep[i];
    s += (i ? ";" : "") + sw.key + "=" +
         (sw.choices.empty() ? FormatDouble(v[i]) : sw.choices.at(static_cast<std::size_t>(v[i])));
  }
  return s;
}

}  // namespace selfright::experiment
