// Where the template holds, measured: each assumption's anchor maps against their base, from the
// rows of its sweep (validity.h).
#include "validity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>

#include "certainty.h"
#include "format.h"
#include "model/engines.h"
#include "svg.h"

namespace selfright::compare {

namespace {

/// The template's agreement with `anchor` on the certain cells of the map (setting, phase): the
/// report's own count (CountOn over Certainty's mask), from the rows.
void CertainAgreement(const std::vector<ResultRow>& rows, const MapKey& at,
                      const std::string& anchor, const std::string& attempt, ShiftRow& row) {
  const auto t = MapsOf(rows, model::kTemplateName, attempt);
  const auto a = MapsOf(rows, anchor, attempt);
  const CertaintyMaps cert = Certainty(rows, attempt);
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

/// Every (value, anchor, attempt, phase) of one key's sweep against its base setting.
}  // namespace

std::vector<ShiftRow> ValidityShifts(const ValidityKey& run, const std::vector<ResultRow>& rows) {
  std::vector<ShiftRow> out;
  std::set<double> phases;
  std::set<std::string> attempts;
  for (const auto& r : rows) phases.insert(r.phase), attempts.insert(r.attempt);
  for (const std::string& anchor : run.anchors) {
    for (const char* att : {model::kWholeAttempt, model::kSingleStrokeAttempt}) {
      if (!attempts.count(att)) continue;
      const auto maps = MapsOf(rows, anchor, att);
      for (const double phase : phases) {
        const MapKey base{run.settings[0], phase};
        if (!maps.count(base)) continue;
        for (std::size_t i = 0; i < run.settings.size(); ++i) {
          const MapKey at{run.settings[i], phase};
          if (!maps.count(at)) continue;
          ShiftRow row{run.values[i], anchor, att, phase};
          double sum = 0;
          for (const auto& s : BoundaryShifts(maps.at(base), maps.at(at))) {
            row.gained += s.gained, row.lost += s.lost;
            if (!std::isnan(s.shift_deg)) sum += s.shift_deg, ++row.crossings;
          }
          if (row.crossings) row.shift_deg = sum / static_cast<double>(row.crossings);
          row.uncertainty_deg = VariantUncertainty(rows, anchor, att, at, maps.at(at));
          CertainAgreement(rows, at, anchor, att, row);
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
  md << "| value | anchor | attempt | phase | boundary shift (deg) | legs crossing | gained | lost "
        "| anchor's numerical uncertainty (deg) | beyond it | template agrees on certain cells "
        "|\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const ShiftRow& r : rows) {
    const bool judged = !std::isnan(r.shift_deg) && !std::isnan(r.uncertainty_deg);
    md << "| " << r.value << " | " << r.anchor << " | " << r.attempt << " | " << G(r.phase) << " | "
       << Deg(r.shift_deg) << " | " << r.crossings << " | " << r.gained << " | " << r.lost << " | "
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
  std::vector<Curve> shift, agree;
  for (const std::string& anchor : run.anchors) {
    for (const char* att : {model::kWholeAttempt, model::kSingleStrokeAttempt}) {
      Curve s{anchor + " " + att,
              model::FindEngine(anchor)->colour,
              std::string(att) != model::kWholeAttempt,
              {}};
      Curve a = s;
      for (std::size_t i = 0; i < run.values.size(); ++i) {
        double sum = 0;
        std::size_t n = 0, ag = 0, cells = 0;
        for (const ShiftRow& r : rows) {
          if (r.anchor != anchor || r.attempt != att || r.value != run.values[i]) continue;
          if (!std::isnan(r.shift_deg)) sum += r.shift_deg, ++n;
          ag += r.agree, cells += r.certain;
        }
        if (n) s.points.push_back({x[i], sum / static_cast<double>(n)});
        if (cells) a.points.push_back({x[i], static_cast<double>(ag) / static_cast<double>(cells)});
      }
      if (!s.points.empty()) shift.push_back(s);
      if (!a.points.empty()) agree.push_back(a);
    }
  }
  return {{"figures/validity_" + run.folder + "_shift.svg",
           CurvesSvg(run.key + ": anchor boundary shift from the base, mean over phases", xlabel,
                     "boundary shift (deg of wing amplitude)", shift, {})},
          {"figures/validity_" + run.folder + "_agreement.svg",
           CurvesSvg(run.key + ": template agreement with the anchor, certain cells", xlabel,
                     "agreement", agree, {}, 0.0, 1.0)}};
}

namespace {

/// The largest |shift| of a key's rows beyond its base (NaN when no map crossed), and where.
const ShiftRow* LargestShift(const ValidityKey& run, const std::vector<ShiftRow>& rows) {
  const ShiftRow* best = nullptr;
  for (const ShiftRow& r : rows) {
    if (r.value == run.values[0] || std::isnan(r.shift_deg)) continue;
    if (!best || std::abs(r.shift_deg) > std::abs(best->shift_deg)) best = &r;
  }
  return best;
}

}  // namespace

std::string ValidityRanking(const std::vector<ValidityKey>& runs,
                            const std::vector<std::vector<ShiftRow>>& rows) {
  std::vector<std::size_t> order(runs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto size = [&](std::size_t i) {
    const ShiftRow* r = LargestShift(runs[i], rows[i]);
    return r ? std::abs(r->shift_deg) : -1.0;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return size(a) > size(b); });
  std::ostringstream md;
  md << "## Ranking\n\nEach assumption by the largest mean boundary shift any of its values "
        "causes in an anchor map (mean over the leg amplitudes where both maps cross), with the "
        "lowest agreement of the template with an anchor on the certain cells over its values "
        "(at the base in brackets).\n\n| rank | key | largest shift (deg) | where (value, anchor, "
        "attempt, phase) | anchor's numerical uncertainty there (deg) | lowest agreement "
        "(base) |\n| --- | --- | --- | --- | --- | --- |\n";
  int rank = 0;
  for (const std::size_t i : order) {
    const ShiftRow* big = LargestShift(runs[i], rows[i]);
    double low = 2, base = 2;  // above any agreement: none measured
    for (const ShiftRow& r : rows[i]) {
      if (!r.certain) continue;
      const double a = static_cast<double>(r.agree) / static_cast<double>(r.certain);
      double& slot = r.value == runs[i].values[0] ? base : low;
      slot = std::min(slot, a);
    }
    md << "| " << ++rank << " | `" << runs[i].key << "` | " << (big ? Deg(big->shift_deg) : "n/a")
       << " | "
       << (big ? big->value + ", " + big->anchor + ", " + big->attempt + ", " + G(big->phase)
               : std::string("-"))
       << " | " << (big && !std::isnan(big->uncertainty_deg) ? Fmt(big->uncertainty_deg, 2) : "-")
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
