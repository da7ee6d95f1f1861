// Cell specs: the experiment as it applies to one cell of a [grid.sweep].
#include "config.h"
#include "config_schema.h"
#include "model/errors.h"
#include "model/grid.h"

namespace selfright::model {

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

}  // namespace selfright::model
