// The report's sections on repeated attempts and measured trials (compare/probabilities.h).
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "format.h"
#include "model/engines.h"
#include "model/number_format.h"
#include "model/repeated.h"
#include "probabilities.h"
#include "svg.h"

namespace selfright::compare {

namespace {

std::string Colour(const std::string& engine) {
  const model::EngineInfo* i = model::FindEngine(engine);
  return i ? i->colour : "#7a3fb0";
}

/// "0.40 [0.17, 0.69]": P with its 95 % Wilson interval.
std::string PWith(long righted, long trials) {
  if (trials == 0) return "n/a";
  const model::Interval w = model::Wilson95(righted, trials);
  return Fmt(static_cast<double>(righted) / static_cast<double>(trials), 2) + " [" + Fmt(w.lo, 2) +
         ", " + Fmt(w.hi, 2) + "]";
}

/// Cells the per-cell table lists at most (the rest are in probabilities.csv).
constexpr std::size_t kTableCap = 60;

void EnsembleTable(std::ostringstream& md, const std::vector<CellProbability>& p, std::size_t n) {
  md << "| engine | variant | setting | wing (deg) | leg (deg) | phase | trials | not valid |";
  for (std::size_t k = 1; k <= n; ++k) md << " P(by " << k << ") |";
  md << " independent P(by " << n << ") |\n|";
  for (std::size_t i = 0; i < 9 + n; ++i) md << " --- |";
  md << "\n";
  std::size_t listed = 0;
  for (const CellProbability& c : p) {
    if (listed++ == kTableCap) break;
    md << "| " << c.engine << " | " << (c.variant.empty() ? "default" : c.variant) << " | "
       << (c.setting.empty() ? "default" : c.setting) << " | " << G(c.wing_deg) << " | "
       << G(c.leg_deg) << " | " << G(c.phase) << " | " << c.trials << " | " << c.not_valid << " |";
    for (std::size_t k = 1; k <= n; ++k) md << " " << PWith(c.righted_by[k - 1], c.trials) << " |";
    md << " " << (c.independent.empty() ? "n/a" : Fmt(c.independent[n - 1], 2)) << " |\n";
  }
  if (p.size() > kTableCap)
    md << "\n" << p.size() - kTableCap << " more ensembles are in probabilities.csv.\n";
}

/// Maps of P(righted within N) per engine, setting and phase, where the grid has two axes.
void Maps(RepeatedReport& out, const std::vector<CellProbability>& p, std::size_t n,
          const FigureStyle& style) {
  std::map<std::tuple<std::string, std::string, double>, std::vector<const CellProbability*>> by;
  std::set<double> wings, legs;
  for (const CellProbability& c : p) {
    if (!c.variant.empty()) continue;
    by[{c.engine, c.setting, c.phase}].push_back(&c);
    wings.insert(c.wing_deg);
    legs.insert(c.leg_deg);
  }
  if (wings.size() < 2 || legs.size() < 2) return;
  const std::vector<double> wv(wings.begin(), wings.end()), lv(legs.begin(), legs.end());
  std::size_t i = 0;
  for (const auto& [key, cells] : by) {
    const auto& [engine, setting, phase] = key;
    std::vector<std::vector<double>> v(lv.size(), std::vector<double>(wv.size(), kNaN));
    for (const CellProbability* c : cells) {
      const auto w = std::find(wv.begin(), wv.end(), c->wing_deg) - wv.begin();
      const auto l = std::find(lv.begin(), lv.end(), c->leg_deg) - lv.begin();
      v[static_cast<std::size_t>(l)][static_cast<std::size_t>(w)] = c->P(n);
    }
    const std::string name = "figures/repeated_" + std::to_string(i++) + ".svg";
    const std::string title = engine + ": P(righted within " + std::to_string(n) +
                              " attempts), phase " + G(phase) +
                              (setting.empty() ? "" : ", " + setting);
    out.figures.push_back({name, HeatmapSvg(title, "wing amplitude (deg)", wv,
                                            "leg amplitude (deg)", lv, v, "P", 1.0, false, style)});
    out.markdown += "![" + title + "](" + name + ")\n\n";
  }
}

/// Every cell's P_B - P_A and whether it is certain.
nlohmann::json CellsJson(const ProbabilityComparison& c) {
  nlohmann::json j = nlohmann::json::array();
  for (const CellDeltaP& d : c.per_cell) {
    j.push_back({{"cell", d.cell},
                 {"wing_amplitude_deg", d.wing_deg},
                 {"leg_amplitude_deg", d.leg_deg},
                 {"phase", d.phase},
                 {"dP", d.dP},
                 {"certain", d.certain}});
  }
  return j;
}

void Comparisons(RepeatedReport& out, std::ostringstream& md,
                 const std::vector<CellProbability>& p) {
  const std::vector<ProbabilityComparison> cmp = CompareProbabilities(p);
  if (cmp.empty()) return;
  const std::size_t n = AttemptsOf(p);
  md << "\nEngines against each other, P(righted within " << n
     << ") on the cells both ran. Certain: both anchors' 95 % intervals overlap and every "
        "numerical variant's interval overlaps its anchor's (the comparison means something "
        "there). Brier: mean (P_A - P_B)^2 over the cells. Contour: where P crosses 0.5 along "
        "wing amplitude, per leg amplitude and phase, mean |B - A|. Every cell's dP is in "
        "agreement.json (repeated.comparisons[].cells_dP).\n\n"
        "| A | B | setting | cells | certain | mean abs dP | max abs dP | Brier | P = 0.5 contour "
        "offset (deg) |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  nlohmann::json j = nlohmann::json::array();
  for (const ProbabilityComparison& c : cmp) {
    md << "| " << c.a << " | " << c.b << " | " << (c.setting.empty() ? "default" : c.setting)
       << " | " << c.cells << " | " << c.certain << " | " << Fmt(c.mean_abs_dP) << " | "
       << Fmt(c.max_abs_dP) << " | " << Fmt(c.brier, 4) << " | "
       << (c.contour_rows ? Fmt(c.mean_abs_contour_offset_deg, 2) + " (" +
                                std::to_string(c.contour_rows) + " rows)"
                          : std::string("n/a"))
       << " |\n";
    j.push_back({{"a", c.a},
                 {"b", c.b},
                 {"setting", c.setting},
                 {"cells", c.cells},
                 {"certain_cells", c.certain},
                 {"mean_abs_dP", JsonNum(c.mean_abs_dP)},
                 {"max_abs_dP", JsonNum(c.max_abs_dP)},
                 {"brier", JsonNum(c.brier)},
                 {"mean_abs_contour_offset_deg", JsonNum(c.mean_abs_contour_offset_deg)},
                 {"contour_rows", c.contour_rows},
                 {"cells_dP", CellsJson(c)}});
  }
  out.json["comparisons"] = j;
}

void MeasuredFigures(RepeatedReport& out, const MeasuredComparison& m,
                     const std::vector<CellProbability>& p, const FigureStyle& style) {
  const std::size_t n = m.attempts;
  std::set<double> wings;
  for (const MeasuredCell& c : m.cells) wings.insert(c.wing_deg);
  std::size_t fig = 0;
  for (const double w : wings) {
    std::vector<Curve> curves;
    for (const EngineVsMeasured& e : m.engines) {
      Curve mid, lo, hi;
      mid.label = e.engine;
      lo.label = e.engine + " 95 % interval";
      mid.colour = lo.colour = hi.colour = Colour(e.engine);
      lo.dashed = hi.dashed = true;
      std::map<double, std::pair<long, long>> by_leg;  // leg -> (righted, trials), phases pooled
      for (const CellProbability& c : p) {
        if (c.engine != e.engine || !c.variant.empty() || std::abs(c.wing_deg - w) > 1e-6) continue;
        by_leg[c.leg_deg].first += c.righted_by[n - 1];
        by_leg[c.leg_deg].second += c.trials;
      }
      for (const auto& [leg, rt] : by_leg) {
        if (rt.second == 0) continue;
        const model::Interval iv = model::Wilson95(rt.first, rt.second);
        mid.points.push_back({leg, static_cast<double>(rt.first) / static_cast<double>(rt.second)});
        lo.points.push_back({leg, iv.lo});
        hi.points.push_back({leg, iv.hi});
      }
      if (mid.points.empty()) continue;
      curves.push_back(mid);
      curves.push_back(lo);
      curves.push_back(hi);
    }
    Curve meas;
    meas.label = "measured (95 % interval)";
    meas.colour = "#7a3fb0";  // no engine's colour
    meas.points_only = true;
    for (const MeasuredCell& c : m.cells) {
      if (c.wing_deg != w || c.reached[n - 1] == 0) continue;
      const double P =
          static_cast<double>(c.righted_by[n - 1]) / static_cast<double>(c.reached[n - 1]);
      const model::Interval iv = model::Wilson95(c.righted_by[n - 1], c.reached[n - 1]);
      meas.points.push_back({c.leg_deg, P});
      meas.error.push_back(P - iv.lo);
      meas.error_hi.push_back(iv.hi - P);
    }
    curves.push_back(meas);
    const std::string name = "figures/measured_" + std::to_string(fig++) + ".svg";
    const std::string title =
        "P(righted within " + std::to_string(n) + " attempts), wing " + G(w) + " deg";
    out.figures.push_back(
        {name, CurvesSvg(title, "leg amplitude (deg)", "P(righted)", curves, {}, 0.0, 1.0, style)});
    out.markdown += "![" + title + "](" + name + ")\n\n";
  }
}

void Measured(RepeatedReport& out, const std::vector<CellProbability>& p,
              const std::vector<experiment::MeasuredAttempt>& measured, const std::string& file,
              const FigureStyle& style) {
  const MeasuredComparison m = CompareMeasured(p, measured);
  out.measured_csv = MeasuredCsv(m, p);
  std::ostringstream md;
  std::size_t trials = 0;
  for (const MeasuredCell& c : m.cells) trials += static_cast<std::size_t>(c.trials);
  md << "\n## Measured trials\n\n"
     << measured.size() << " measured attempts in " << trials << " trials at " << m.cells.size()
     << " cells, from " << file
     << ". Each engine's ensemble at a measured cell is its default variant at that wing and leg "
        "amplitude (at the measured phase, or pooled over the run's starting phases when the "
        "file gives none). Brier: mean over measured trials of (P_engine(righted within N_i) - "
        "y_i)^2, N_i the trial's attempts (at most "
     << m.attempts
     << "). Log-likelihood: the sum over measured attempts of log P_engine(that attempt's "
        "outcome | not righted before), each probability kept within half a replicate of 0 and 1. "
        "Outside: cells where the engine's P(righted within "
     << m.attempts
     << ") lies outside the measured 95 % Wilson interval (measured_comparison.csv "
        "has every k).\n\n| engine | cells | trials | Brier | log-likelihood | "
        "cells outside |\n| --- | --- | --- | --- | --- | --- |\n";
  nlohmann::json j = nlohmann::json::array();
  for (const EngineVsMeasured& e : m.engines) {
    md << "| " << e.engine << " | " << e.cells << " | " << e.trials << " | " << Fmt(e.brier, 4)
       << " | " << Fmt(e.log_likelihood, 2) << " | " << e.outside.size() << " |\n";
    j.push_back({{"engine", e.engine},
                 {"cells", e.cells},
                 {"trials", e.trials},
                 {"brier", JsonNum(e.brier)},
                 {"log_likelihood", JsonNum(e.log_likelihood)},
                 {"cells_outside", e.outside}});
    out.summary += "measured trials: " + e.engine + " Brier " + Fmt(e.brier, 4) + ", " +
                   std::to_string(e.outside.size()) + " of " + std::to_string(e.cells) +
                   " cells outside the measured interval\n";
  }
  for (const EngineVsMeasured& e : m.engines) {
    for (const std::string& o : e.outside) md << "\n- " << e.engine << ", " << o;
  }
  if (!m.not_run.empty()) {
    md << "\n\nMeasured cells no engine ran (not scored): ";
    for (std::size_t i = 0; i < m.not_run.size(); ++i) md << (i ? "; " : "") << m.not_run[i];
  }
  md << "\n\n";
  out.markdown += md.str();
  out.json["measured"] = {{"file", file}, {"engines", j}, {"cells_not_run", m.not_run}};
  MeasuredFigures(out, m, p, style);
}

}  // namespace

RepeatedReport RepeatedSection(const std::vector<ResultRow>& rows,
                               const std::vector<experiment::MeasuredAttempt>& measured,
                               const std::string& measured_file, const FigureStyle& style) {
  RepeatedReport out;
  const std::vector<CellProbability> p = Probabilities(rows);
  if (p.empty()) return out;
  const std::size_t n = AttemptsOf(p);
  out.probabilities_csv = ProbabilitiesCsv(p);
  std::size_t replicates = 0, not_valid = 0;
  for (const CellProbability& c : p) {
    replicates = std::max(replicates, static_cast<std::size_t>(c.trials + c.not_valid));
    not_valid += static_cast<std::size_t>(c.not_valid);
  }
  std::ostringstream md;
  md << "\n## Repeated attempts\n\nUp to " << n << " wing cycles per trial, " << replicates
     << " replicates per cell; after a failed cycle the robot goes on from the state it was left "
        "in (the template settles on its back: docs/template.md). P(by k): the share of a cell's "
        "replicates righted by attempt k (a success while closing counts: the robot is right side "
        "up), with its 95 % Wilson interval; "
     << not_valid
     << " replicates had no valid outcome and are not counted. Independent: the P(by N) the "
        "engine's single-attempt map predicts if attempts were independent, 1 - prod (1 - "
        "p(phi_k)) over each replicate's drawn phases (nearest grid phase; n/a where the run has "
        "fewer than "
     << kPhaseMapMin
     << " phases of whole attempts there). Where it and the ensemble part, the state a failed "
        "attempt leaves behind matters. Every row is in probabilities.csv.\n\n";
  EnsembleTable(md, p, n);
  Comparisons(out, md, p);
  md << "\n";
  out.markdown = md.str() + out.markdown;
  Maps(out, p, n, style);
  out.json["attempts"] = n;
  out.json["replicates"] = replicates;
  out.json["not_valid"] = not_valid;
  out.summary = "repeated attempts: " + std::to_string(p.size()) + " ensembles of up to " +
                std::to_string(replicates) + " replicates, " + std::to_string(not_valid) +
                " replicates without a valid outcome; probabilities.csv\n";
  if (!measured.empty()) Measured(out, p, measured, measured_file, style);
  return out;
}

}  // namespace selfright::compare
