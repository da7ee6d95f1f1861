// Where the template holds, measured: each assumption's anchor maps against their base, from the
// rows of its sweep (validity.h).
#include "validity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include "certainty.h"
#include "format.h"
#include "model/engines.h"
#include "svg.h"

namespace selfright::compare {

namespace {

/// The template's agreement with `anchor` on the certain cells of the map (setting, phase): the
/// report's own count (CountOn over Certainty's mask).
void CertainAgreement(const std::map<MapKey, OutcomeMap>& t, const std::map<MapKey, OutcomeMap>& a,
                      const CertaintyMaps& cert, const MapKey& at, ShiftRow& row) {
  if (!t.count(at) || !a.count(at) || !cert.count(at)) return;
  const CellCounts c = CountOn(t.at(at), a.at(at), &cert.at(at));
  row.certain = c.cells;
  row.agree = c.both_succeed + c.both_fail;
}

/// The largest boundary shift any numerical variant of `anchor` shows against its default at
/// this setting and phase (NaN when none ran).
double VariantUncertainty(const std::vector<ResultRow>& rows, const std::string& anchor,
                          const std::string& attempt, const MapKey& at, const OutcomeMap& def) {
  std::set<std::string> variants;
  for (const auto& r : rows)
    if (r.engine == anchor && !r.variant.empty()) variants.insert(r.variant);
  double worst = kNaN;
  for (const std::string& v : variants) {
    const auto vm = MapsOf(rows, anchor, attempt, v);
    if (!vm.count(at)) continue;
    for (const auto& s : BoundaryShifts(def, vm.at(at))) {
      if (std::isnan(s.shift_deg)) continue;
      worst = std::isnan(worst) ? std::abs(s.shift_deg) : std::max(worst, std::abs(s.shift_deg));
    }
  }
  return worst;
}

/// `m` with every cell not certain in both masks left out (no outcome).
OutcomeMap OnCertain(OutcomeMap m, const std::vector<std::vector<CellCertainty>>* a,
                     const std::vector<std::vector<CellCertainty>>* b) {
  for (std::size_t l = 0; l < m.leg_deg.size(); ++l) {
    for (std::size_t w = 0; w < m.wing_deg.size(); ++w) {
      if ((a && !(*a)[l][w].certain) || (b && !(*b)[l][w].certain)) m.outcome[l][w] = -1;
    }
  }
  return m;
}

/// One map against its base, on the cells both hold: the legs' shifts, the legs where the
/// boundary leaves the grid, the cells gained and lost.
void MeasureShift(const OutcomeMap& base, const OutcomeMap& at, ShiftRow& row) {
  double sum = 0;
  for (const auto& s : BoundaryShifts(base, at)) {
    row.gained += s.gained, row.lost += s.lost;
    const bool a = s.a.kind == "crossing", b = s.b.kind == "crossing";
    if (a && b) sum += s.shift_deg, ++row.crossings;
    if (a != b && s.a.kind != "no_data" && s.b.kind != "no_data") ++row.leaves_grid;
  }
  for (std::size_t l = 0; l < at.leg_deg.size(); ++l) {
    for (std::size_t w = 0; w < at.wing_deg.size(); ++w) row.cells += at.at(l, w) >= 0;
  }
  if (row.crossings && !row.leaves_grid) row.shift_deg = sum / static_cast<double>(row.crossings);
}

}  // namespace

bool TemplateReads(const std::string& key) {
  return key.rfind("robot.", 0) == 0 || key.rfind("template.", 0) == 0;
}

std::vector<ShiftRow> ValidityShifts(const ValidityKey& run, const std::vector<ResultRow>& rows) {
  std::vector<ShiftRow> out;
  std::set<double> phases;
  std::set<std::string> attempts;
  for (const auto& r : rows) phases.insert(r.phase), attempts.insert(r.attempt);
  std::vector<std::string> engines = run.anchors;
  if (TemplateReads(run.key)) engines.push_back(model::kTemplateName);
  for (const char* att : {model::kWholeAttempt, model::kSingleStrokeAttempt}) {
    if (!attempts.count(att)) continue;
    const CertaintyMaps cert = Certainty(rows, att);
    const auto tmaps = MapsOf(rows, model::kTemplateName, att);
    const auto mask = [&](const MapKey& k) { return cert.count(k) ? &cert.at(k) : nullptr; };
    for (const std::string& engine : engines) {
      const bool anchor = engine != model::kTemplateName;
      const auto maps = MapsOf(rows, engine, att);
      for (const double phase : phases) {
        const MapKey base{run.settings[0], phase};
        if (!maps.count(base)) continue;
        for (std::size_t i = 0; i < run.settings.size(); ++i) {
          const MapKey at{run.settings[i], phase};
          if (!maps.count(at)) continue;
          ShiftRow row{run.values[i], engine, att, phase};
          if (anchor) {
            MeasureShift(OnCertain(maps.at(base), mask(base), mask(at)),
                         OnCertain(maps.at(at), mask(base), mask(at)), row);
            row.uncertainty_deg = VariantUncertainty(rows, engine, att, at, maps.at(at));
            CertainAgreement(tmaps, maps, cert, at, row);
          } else {
            MeasureShift(maps.at(base), maps.at(at), row);
          }
          out.push_back(row);
        }
      }
    }
  }
  return out;
}

namespace {

std::string Deg(double v) {
  if (std::isnan(v)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%+.2f", v);
  return b;
}
/// A row's shift, or that its boundary leaves the grid.
std::string ShiftText(const ShiftRow& r) {
  if (r.leaves_grid)
    return "the boundary leaves the grid (" + std::to_string(r.leaves_grid) +
           (r.leaves_grid == 1 ? " leg)" : " legs)");
  return Deg(r.shift_deg);
}
std::string Fraction(std::size_t a, std::size_t n) {
  if (n == 0) return "-";
  char b[48];
  std::snprintf(b, sizeof b, "%zu of %zu (%.3f)", a, n,
                static_cast<double>(a) / static_cast<double>(n));
  return b;
}

}  // namespace

std::string ValiditySection(const ValidityKey& run, const std::vector<ShiftRow>& rows) {
  std::ostringstream md;
  md << "## `" << run.key << "`\n\n"
     << run.reason << ". Values: " << run.values[0] << " (the base)";
  for (std::size_t i = 1; i < run.values.size(); ++i) md << ", " << run.values[i];
  md << ". Anchors: " << (run.anchors.empty() ? "none" : "");
  for (std::size_t i = 0; i < run.anchors.size(); ++i) md << (i ? ", " : "") << run.anchors[i];
  md << ". Its sweep: [`" << run.folder << "/`](" << run.folder << "/report.md).\n\n";
  for (const std::string& d : run.dropped) md << "Left out: " << d << "\n\n";
  md << "![" << run.key << ": shift](figures/validity_" << run.folder << "_shift.svg)\n!["
     << run.key << ": agreement](figures/validity_" << run.folder << "_agreement.svg)\n\n";
  md << "Each anchor's map is compared with its base on the cells certain at both settings (both "
        "anchors agree and keep their outcomes under their variants there; the rest left out of "
        "both maps)"
     << (TemplateReads(run.key) ? "; the template reads this key, so its own map's shift is given "
                                  "too, on every cell"
                                : "")
     << ". A shift is the mean over the legs where both maps cross; where one map's boundary "
        "leaves the grid at a leg, no mean is taken.\n\n";
  md << "| value | engine | attempt | phase | boundary shift (deg) | legs crossing | cells | "
        "gained | lost | anchor's numerical uncertainty (deg) | beyond it | template agrees on "
        "certain cells |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- "
        "|\n";
  for (const ShiftRow& r : rows) {
    const bool judged = !std::isnan(r.shift_deg) && !std::isnan(r.uncertainty_deg);
    md << "| " << r.value << " | " << r.anchor << " | " << r.attempt << " | " << G(r.phase) << " | "
       << ShiftText(r) << " | " << r.crossings << " | " << r.cells << " | " << r.gained << " | "
       << r.lost << " | "
       << (std::isnan(r.uncertainty_deg) ? std::string("-") : Fmt(r.uncertainty_deg, 2)) << " | "
       << (judged ? (std::abs(r.shift_deg) > r.uncertainty_deg ? "yes" : "no") : "-") << " | "
       << Fraction(r.agree, r.certain) << " |\n";
  }
  md << "\n";
  return md.str();
}

namespace {

/// x of each value in the figures: the numbers when every value is a finite number, else the
/// values' positions (0 = the base), said in the axis label.
std::vector<double> FigureX(const ValidityKey& run, std::string& label) {
  std::vector<double> x;
  for (const std::string& v : run.values) {
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (end == v.c_str() || *end != '\0' || !std::isfinite(d)) {
      x.clear();
      label = run.key + " (position in the list:";
      for (std::size_t i = 0; i < run.values.size(); ++i)
        label += " " + std::to_string(i) + " = " + run.values[i];
      label += ")";
      for (std::size_t i = 0; i < run.values.size(); ++i) x.push_back(static_cast<double>(i));
      return x;
    }
    x.push_back(d);
  }
  label = run.key;
  return x;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> ValidityFigures(
    const ValidityKey& run, const std::vector<ShiftRow>& rows) {
  std::string xlabel;
  const std::vector<double> x = FigureX(run, xlabel);
  std::set<double> phases;
  for (const ShiftRow& r : rows) phases.insert(r.phase);
  std::vector<std::string> engines = run.anchors;
  if (TemplateReads(run.key)) engines.push_back(model::kTemplateName);
  std::vector<Curve> shift, agree;
  for (const std::string& engine : engines) {
    for (const char* att : {model::kWholeAttempt, model::kSingleStrokeAttempt}) {
      for (const double phase : phases) {
        const model::EngineInfo* info = model::FindEngine(engine);
        Curve s{engine + " " + att + " " + G(phase),
                info ? info->colour : "#000000",
                std::string(att) != model::kWholeAttempt,
                {}};
        Curve a = s;
        for (std::size_t i = 0; i < run.values.size(); ++i) {
          for (const ShiftRow& r : rows) {
            if (r.anchor != engine || r.attempt != att || r.phase != phase ||
                r.value != run.values[i])
              continue;
            if (!std::isnan(r.shift_deg)) {
              s.points.push_back({x[i], r.shift_deg});
              s.error.push_back(r.uncertainty_deg);
            }
            if (r.certain)
              a.points.push_back(
                  {x[i], static_cast<double>(r.agree) / static_cast<double>(r.certain)});
          }
        }
        if (!s.points.empty()) shift.push_back(s);
        if (!a.points.empty()) agree.push_back(a);
      }
    }
  }
  return {
      {"figures/validity_" + run.folder + "_shift.svg",
       CurvesSvg(run.key + ": boundary shift from the base on certain cells, per phase (bars: the "
                           "anchor's numerical uncertainty)",
                 xlabel, "boundary shift (deg of wing amplitude)", shift, {})},
      {"figures/validity_" + run.folder + "_agreement.svg",
       CurvesSvg(run.key + ": template agreement with the anchor, certain cells", xlabel,
                 "agreement", agree, {}, 0.0, 1.0)}};
}

namespace {

/// What a row changed on the certain cells, for ranking: the cells gained and lost (robust where
/// a ragged map's boundary leaves the grid), then |shift| (0 where none is measured).
std::pair<std::size_t, double> RankSize(const ShiftRow& r) {
  return {r.gained + r.lost, std::isnan(r.shift_deg) ? 0.0 : std::abs(r.shift_deg)};
}

/// The row of a key's sweep (beyond its base) that changed most, by `size`; the template's rows
/// when `engine_is_template`, else the anchors'. Null when none has a size.
template <class Size>
const ShiftRow* Largest(const ValidityKey& run, const std::vector<ShiftRow>& rows,
                        bool engine_is_template, Size size) {
  const ShiftRow* best = nullptr;
  for (const ShiftRow& r : rows) {
    if (r.value == run.values[0] || (r.anchor == model::kTemplateName) != engine_is_template)
      continue;
    if (!best || size(r) > size(*best)) best = &r;
  }
  return best;
}
const ShiftRow* MostChanged(const ValidityKey& run, const std::vector<ShiftRow>& rows,
                            bool engine_is_template) {
  return Largest(run, rows, engine_is_template, RankSize);
}
/// The largest |shift| where the boundary stays on the grid (null when none was measured).
const ShiftRow* LargestShift(const ValidityKey& run, const std::vector<ShiftRow>& rows,
                             bool engine_is_template) {
  const ShiftRow* r = Largest(run, rows, engine_is_template, [](const ShiftRow& x) {
    return std::isnan(x.shift_deg) ? -1.0 : std::abs(x.shift_deg);
  });
  return r && !std::isnan(r->shift_deg) ? r : nullptr;
}
std::string Where(const ShiftRow& r) {
  return r.value + ", " + r.anchor + ", " + r.attempt + ", " + G(r.phase);
}

}  // namespace

std::string ValidityRanking(const std::vector<ValidityKey>& runs,
                            const std::vector<std::vector<ShiftRow>>& rows) {
  std::vector<std::size_t> order(runs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  // A key none of whose values leaves a certain cell measured nothing: it ranks last and says so.
  const auto compared = [&](std::size_t i) {
    std::size_t cells = 0;
    for (const ShiftRow& r : rows[i]) {
      if (r.anchor != model::kTemplateName && r.value != runs[i].values[0]) cells += r.cells;
    }
    return cells;
  };
  const auto size = [&](std::size_t i) {
    const ShiftRow* r = MostChanged(runs[i], rows[i], false);
    return r && compared(i) ? RankSize(*r) : std::pair<std::size_t, double>{0, -1.0};
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return size(a) > size(b); });
  std::ostringstream md;
  md << "## Ranking\n\nEach assumption by the most cells any of its values changes in one anchor "
        "map (gained and lost, then the shift), counted only on the cells certain at both the "
        "value and the base, one phase and attempt at a time (phases are never averaged). Beside "
        "it: that map's shift (the mean over the leg amplitudes where both maps cross, or that "
        "its boundary leaves the grid), the key's largest shift where the boundary stays on the "
        "grid, how many of its anchor maps have a boundary that leaves the grid, the template's "
        "own largest shift where it reads the key, and the lowest agreement of the template with "
        "an anchor on the certain cells over its values (at the base in brackets).\n\n| rank | "
        "key | most cells changed (gained / lost) | where (value, anchor, attempt, phase) | its "
        "shift (deg) | anchor's numerical uncertainty there (deg) | largest shift on the grid "
        "(deg, where) | maps leaving the grid | the template's own largest shift (deg) | lowest "
        "agreement (base) |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  int rank = 0;
  for (const std::size_t i : order) {
    const ShiftRow* big = compared(i) ? MostChanged(runs[i], rows[i], false) : nullptr;
    const ShiftRow* far = LargestShift(runs[i], rows[i], false);
    const ShiftRow* own = MostChanged(runs[i], rows[i], true);
    double low = 2, base = 2;  // above any agreement: none measured
    std::size_t leaving = 0, maps = 0;
    for (const ShiftRow& r : rows[i]) {
      if (r.anchor == model::kTemplateName || r.value == runs[i].values[0]) continue;
      ++maps;
      leaving += r.leaves_grid > 0;
    }
    for (const ShiftRow& r : rows[i]) {
      if (!r.certain) continue;
      const double a = static_cast<double>(r.agree) / static_cast<double>(r.certain);
      double& slot = r.value == runs[i].values[0] ? base : low;
      slot = std::min(slot, a);
    }
    md << "| " << ++rank << " | `" << runs[i].key << "` | "
       << (big ? std::to_string(big->gained + big->lost) + " (" + std::to_string(big->gained) +
                     " / " + std::to_string(big->lost) + ")"
               : std::string("none measured: no cell is certain at its values"))
       << " | " << (big ? Where(*big) : std::string("-")) << " | "
       << (big ? ShiftText(*big) : std::string("-")) << " | "
       << (big && !std::isnan(big->uncertainty_deg) ? Fmt(big->uncertainty_deg, 2) : "-") << " | "
       << (far ? Deg(far->shift_deg) + " (" + Where(*far) + ")" : std::string("-")) << " | "
       << leaving << " of " << maps << " | "
       << (!TemplateReads(runs[i].key) ? std::string("does not read it")
           : own
               ? ShiftText(*own) + " (" + own->value + ", " + own->attempt + ", " + G(own->phase) +
                     "; " + std::to_string(own->gained) + " / " + std::to_string(own->lost) + ")"
               : std::string("n/a"))
       << " | " << (low <= 1 ? Fmt(low) : "-") << " (" << (base <= 1 ? Fmt(base) : "-") << ") |\n";
  }
  md << "\n";
  return md.str();
}

nlohmann::json ValidityJson(const ValidityKey& run, const std::vector<ShiftRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const ShiftRow& r : rows) {
    j.push_back({{"value", r.value},
                 {"anchor", r.anchor},
                 {"attempt", r.attempt},
                 {"phase", r.phase},
                 {"shift_deg", JsonNum(r.shift_deg)},
                 {"legs_crossing", r.crossings},
                 {"legs_leaving_grid", r.leaves_grid},
                 {"cells_compared", r.cells},
                 {"gained", r.gained},
                 {"lost", r.lost},
                 {"numerical_uncertainty_deg", JsonNum(r.uncertainty_deg)},
                 {"certain_cells", r.certain},
                 {"certain_agree", r.agree}});
  }
  return {{"key", run.key},
          {"folder", run.folder},
          {"values", run.values},
          {"anchors", run.anchors},
          {"left_out", run.dropped},
          {"exit_code", run.exit_code},
          {"rows", j}};
}

}  // namespace selfright::compare
