// Maps, pairings and the report of a results folder.
#include "report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "agreement.h"
#include "analysis.h"
#include "format.h"
#include "svg.h"

namespace selfright::compare {

namespace {

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

nlohmann::json JsonNum(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

struct Key {
  std::string engine, attempt;
  bool operator<(const Key& o) const { return std::tie(engine, attempt) < std::tie(o.engine, o.attempt); }
};

}  // namespace

std::vector<ResultRow> ParseResultsCsv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("results table is empty");
  const auto head = SplitCsvLine(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < head.size(); ++i) col[head[i]] = i;
  const char* need[] = {"cell_index", "engine", "attempt", "wing_amplitude_deg", "leg_amplitude_deg", "phase", "setting", "outcome",
                        "predicted_outcome", "margin_J", "W_wing_J", "W_leg_J", "E_collision_J"};
  for (const char* n : need) {
    if (!col.count(n)) throw std::runtime_error(std::string("results table has no column ") + n);
  }
  std::vector<ResultRow> rows;
  long number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const auto f = SplitCsvLine(line);
    if (f.size() != head.size()) throw std::runtime_error("results table line " + std::to_string(number) + " has " + std::to_string(f.size()) + " fields, not " + std::to_string(head.size()));
    try {
      ResultRow r;
      r.cell = std::stoul(f[col["cell_index"]]);
      r.engine = f[col["engine"]];
      r.attempt = f[col["attempt"]];
      r.wing_deg = std::stod(f[col["wing_amplitude_deg"]]);
      r.leg_deg = std::stod(f[col["leg_amplitude_deg"]]);
      r.phase = std::stod(f[col["phase"]]);
      r.setting = f[col["setting"]];
      r.outcome = f[col["outcome"]];
      r.predicted = f[col["predicted_outcome"]];
      r.margin_J = std::stod(f[col["margin_J"]]);
      r.W_wing_J = std::stod(f[col["W_wing_J"]]);
      r.W_leg_J = std::stod(f[col["W_leg_J"]]);
      r.E_collision_J = std::stod(f[col["E_collision_J"]]);
      const auto opt = [&](const char* name) { return col.count(name) ? std::stod(f[col[name]]) : kNaN; };
      r.W_start_J = opt("W_start_J");
      r.W_rotation_J = opt("W_rotation_J");
      r.W_stop_J = opt("W_stop_J");
      r.E_cum_J = opt("E_cum_J");
      r.E_barrier_J = opt("E_barrier_J");
      rows.push_back(r);
    } catch (const std::logic_error&) {
      throw std::runtime_error("results table line " + std::to_string(number) + " has a malformed number");
    }
  }
  return rows;
}

std::map<MapKey, OutcomeMap> MapsOf(const std::vector<ResultRow>& rows, const std::string& engine, const std::string& attempt) {
  std::set<double> wings, legs;
  for (const auto& r : rows) {
    wings.insert(r.wing_deg);
    legs.insert(r.leg_deg);
  }
  const std::vector<double> wv(wings.begin(), wings.end()), lv(legs.begin(), legs.end());
  std::map<MapKey, OutcomeMap> out;
  const bool prediction = attempt == "prediction";
  for (const auto& r : rows) {
    if (r.engine != engine || r.attempt != (prediction ? "whole" : attempt)) continue;
    const MapKey key{r.setting, r.phase};
    if (!out.count(key)) {
      OutcomeMap m;
      m.phase = r.phase;
      m.wing_deg = wv;
      m.leg_deg = lv;
      m.outcome.assign(lv.size(), std::vector<int>(wv.size(), -1));
      m.margin.assign(lv.size(), std::vector<double>(wv.size(), kNaN));
      out[key] = m;
    }
    OutcomeMap& m = out[key];
    const auto l = static_cast<std::size_t>(std::lower_bound(lv.begin(), lv.end(), r.leg_deg) - lv.begin());
    const auto w = static_cast<std::size_t>(std::lower_bound(wv.begin(), wv.end(), r.wing_deg) - wv.begin());
    const bool valid = r.outcome == "success" || r.outcome == "failure" || r.outcome == "success_while_closing";
    m.outcome[l][w] = prediction ? (r.predicted == "success" ? 1 : 0) : valid ? (r.outcome == "success" ? 1 : 0) : -1;
    m.margin[l][w] = r.margin_J;
  }
  return out;
}

ReportFiles MakeReport(const std::vector<ResultRow>& rows, const std::string& title, const std::string& provenance_md,
                       const RefinedBoundaries& refined, const ReportOptions& options) {
  ReportFiles out;
  std::set<double> phases, wings, legs;
  std::set<std::string> settings;
  for (const auto& r : rows) {
    settings.insert(r.setting);
    phases.insert(r.phase);
    wings.insert(r.wing_deg);
    legs.insert(r.leg_deg);
  }
  const std::vector<double> wv(wings.begin(), wings.end()), lv(legs.begin(), legs.end());
  // Maps per (phase, engine, attempt), and the template's prediction.
  std::map<MapKey, std::map<Key, OutcomeMap>> maps;
  for (const char* eng : {"template", "bullet"}) {
    for (const char* att : {"whole", "single_stroke", "prediction"}) {
      if (std::string(eng) == "bullet" && std::string(att) == "prediction") continue;
      for (auto& [where, m] : MapsOf(rows, eng, att)) maps[where][Key{eng, att}] = m;
    }
  }
  struct Pairing {
    const char* name;
    Key a, b;
    const char* what;
  };
  const Pairing pairings[] = {
      {"whole_attempt", {"template", "whole"}, {"bullet", "whole"}, "template whole attempt vs anchor whole attempt"},
      {"single_stroke", {"template", "single_stroke"}, {"bullet", "single_stroke"}, "template single stroke vs anchor single stroke"},
      {"prediction", {"template", "prediction"}, {"bullet", "single_stroke"}, "template Eq. 22 prediction vs anchor single stroke (Fig. 7)"},
  };
  nlohmann::json jmaps = nlohmann::json::array();
  std::ostringstream md, sum;
  md << "# " << title << "\n\nTemplate vs Bullet anchor over the grid: " << wv.size() << " wing x " << lv.size()
     << " leg amplitudes x " << phases.size() << " phases. Success means the CoM passed over a wing tip before the wings "
     << "started to close. Boundary offset: anchor boundary minus template boundary, in degrees of wing amplitude "
     << "(positive: the anchor needs more).\n\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-14s %-6s %6s %9s %9s %10s %7s %12s%s\n", "pairing", "phase", "cells", "template", "anchor",
                "agreement", "kappa", "offset_deg", settings.size() > 1 ? "  setting" : "");
  sum << line;
  std::map<std::string, std::size_t> setting_index;
  for (const auto& s : settings) setting_index.emplace(s, setting_index.size());
  for (const auto& [where, byk] : maps) {
    const double phase = where.second;
    const std::string& setting = where.first;
    const std::string tag = (settings.size() > 1 ? "s" + std::to_string(setting_index[setting]) + "_" : std::string()) +
                            "phase_" + Fmt(phase, 4, true);
    const std::string fig = "figures/" + tag + ".svg";
    const std::string where_text = "phase " + Fmt(phase, 4, true) + (setting.empty() ? "" : ", " + setting);
    md << "## " << where_text << "\n\n![" << where_text << "](" << fig << ")\n\n";
    md << "| pairing | cells | template successes | anchor successes | agreement | kappa | template only | anchor only | mean abs boundary offset (deg) |\n";
    md << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (const Pairing& p : pairings) {
      if (!byk.count(p.a) || !byk.count(p.b)) continue;
      const OutcomeMap& a = byk.at(p.a);
      const OutcomeMap& b = byk.at(p.b);
      const auto ab = std::string(p.name) == "prediction" ? MarginBoundary(a) : OutcomeBoundary(a);
      const auto bb = OutcomeBoundary(b);
      const Agreement g = Compare(a, b, ab, bb);
      nlohmann::json offs = nlohmann::json::array();
      for (std::size_t l = 0; l < lv.size(); ++l) {
        offs.push_back({{"leg_amplitude_deg", lv[l]}, {"offset_deg", JsonNum(g.boundary_offset_deg[l])},
                        {"template_boundary_deg", JsonNum(ab[l].wing_deg)}, {"template_boundary", ab[l].kind},
                        {"anchor_boundary_deg", JsonNum(bb[l].wing_deg)}, {"anchor_boundary", bb[l].kind}});
      }
      nlohmann::json dis = nlohmann::json::array();
      for (const auto& d : g.disagreements) {
        dis.push_back({{"wing_amplitude_deg", d.wing_deg}, {"leg_amplitude_deg", d.leg_deg},
                       {"succeeds_in", d.a_success ? "template" : "anchor"},
                       {"distance_from_template_boundary_deg", JsonNum(d.distance_deg)}});
      }
      // Refined anchor boundary (bisection along wing amplitude), when the run asked for it.
      nlohmann::json refined_json = nullptr;
      double refined_mean = kNaN;
      if (auto it = refined.find({where, p.b.attempt}); it != refined.end()) {
        refined_json = nlohmann::json::array();
        double rsum = 0;
        int cnt = 0;
        for (std::size_t l = 0; l < lv.size() && l < it->second.size(); ++l) {
          const BoundaryPoint& rb = it->second[l];
          const bool both = rb.kind == "crossing" && ab[l].kind == "crossing";
          const double off = both ? rb.wing_deg - ab[l].wing_deg : kNaN;
          if (both) {
            rsum += std::abs(off);
            ++cnt;
          }
          refined_json.push_back({{"leg_amplitude_deg", lv[l]}, {"anchor_boundary_deg", JsonNum(rb.wing_deg)},
                                  {"anchor_boundary", rb.kind}, {"offset_deg", JsonNum(off)}});
        }
        if (cnt > 0) refined_mean = rsum / cnt;
      }
      const std::size_t ts = g.both_succeed + g.a_only, as = g.both_succeed + g.b_only;
      jmaps.push_back({{"phase", phase}, {"setting", setting}, {"pairing", p.name}, {"description", p.what}, {"cells", g.cells},
                       {"agree", g.both_succeed + g.both_fail}, {"agreement", JsonNum(g.agreement)},
                       {"kappa", JsonNum(g.kappa)}, {"both_succeed", g.both_succeed}, {"both_fail", g.both_fail},
                       {"template_only", g.a_only}, {"anchor_only", g.b_only}, {"template_successes", ts},
                       {"anchor_successes", as}, {"boundary_offset_deg", offs},
                       {"mean_abs_boundary_offset_deg", JsonNum(g.mean_abs_offset_deg)}, {"disagreements", dis},
                       {"refined_boundary_offset_deg", refined_json},
                       {"refined_mean_abs_boundary_offset_deg", JsonNum(refined_mean)}, {"figure", fig}});
      md << "| " << p.what << " | " << g.cells << " | " << ts << " | " << as << " | " << Fmt(g.agreement) << " | "
         << Fmt(g.kappa) << " | " << g.a_only << " | " << g.b_only << " | " << Fmt(g.mean_abs_offset_deg, 2) << " |\n";
      std::snprintf(line, sizeof line, "%-14s %-6g %6zu %9zu %9zu %10s %7s %12s%s\n", p.name, phase, g.cells, ts, as,
                    Fmt(g.agreement).c_str(), Fmt(g.kappa).c_str(), Fmt(g.mean_abs_offset_deg, 2).c_str(),
                    settings.size() > 1 ? ("  " + setting).c_str() : "");
      sum << line;
    }
    md << "\n";
    // Figure: template margin heatmap, anchor whole-attempt outcomes, boundary lines.
    const Key tw{"template", "whole"}, bw{"bullet", "whole"}, bs{"bullet", "single_stroke"}, ts{"template", "single_stroke"};
    const OutcomeMap heat = byk.count(tw) ? byk.at(tw) : byk.begin()->second;
    const OutcomeMap& marks = byk.count(bw) ? byk.at(bw) : heat;
    std::vector<BoundaryLine> lines;
    lines.push_back({"template Eq. 22 (margin = 0)", "black", false, MarginBoundary(heat)});
    if (byk.count(tw)) lines.push_back({"template whole attempt", "black", true, OutcomeBoundary(byk.at(tw))});
    if (byk.count(bw)) lines.push_back({"anchor whole attempt", "#e08000", false, OutcomeBoundary(byk.at(bw))});
    if (byk.count(bs)) lines.push_back({"anchor single stroke", "#e08000", true, OutcomeBoundary(byk.at(bs))});
    out.figures.push_back({fig, OverlaySvg(where_text + ": template margin, anchor outcomes", heat, marks,
                                           byk.count(bw) ? "anchor" : "template", lines)});
  }
  // Phase x leg amplitude maps (Fig. 1F layout) when the grid has several phases.
  if (phases.size() >= 3 && settings.size() == 1) {
    const std::string only = *settings.begin();
    const std::vector<double> pv(phases.begin(), phases.end());
    const std::size_t w_mid = wv.size() / 2;
    for (const char* eng : {"template", "bullet"}) {
      std::vector<std::vector<int>> o(lv.size(), std::vector<int>(pv.size(), -1));
      bool any = false;
      for (std::size_t i = 0; i < pv.size(); ++i) {
        const auto& byk = maps[MapKey{only, pv[i]}];
        const Key k{eng, "whole"};
        if (!byk.count(k)) continue;
        any = true;
        for (std::size_t l = 0; l < lv.size(); ++l) o[l][i] = byk.at(k).outcome[l][w_mid];
      }
      if (!any) continue;
      const std::string fig = std::string("figures/phase_leg_") + eng + ".svg";
      out.figures.push_back({fig, OutcomeGridSvg(std::string(eng) + " outcomes at wing amplitude " + Fmt(wv[w_mid], 4, true) + " deg",
                                                 "phase", pv, "leg oscillation amplitude (deg)", lv, o)});
      md << "## Phase x leg amplitude (" << eng << ")\n\n![" << eng << "](" << fig << ")\n\n";
    }
  }
  // Energy terms of the whole attempt, template vs anchor, per cell.
  std::ostringstream ecsv;
  ecsv << "cell_index,phase,wing_amplitude_deg,leg_amplitude_deg,template_W_wing_J,anchor_W_wing_J,template_W_leg_J,"
          "anchor_W_leg_J,template_E_collision_J,anchor_E_collision_J\n";
  std::map<std::size_t, std::pair<const ResultRow*, const ResultRow*>> pairs;
  for (const auto& r : rows) {
    if (r.attempt != "whole") continue;
    (r.engine == "template" ? pairs[r.cell].first : pairs[r.cell].second) = &r;
  }
  for (const auto& [cell, pr] : pairs) {
    if (!pr.first || !pr.second) continue;
    const ResultRow &t = *pr.first, &b = *pr.second;
    ecsv << cell << "," << t.phase << "," << t.wing_deg << "," << t.leg_deg << "," << t.W_wing_J << "," << b.W_wing_J << ","
         << t.W_leg_J << "," << b.W_leg_J << "," << t.E_collision_J << "," << b.E_collision_J << "\n";
  }
  out.energy_csv = ecsv.str();
  md << "Per-cell energy terms of both engines (W_wing, W_leg, E_collision): `energy_comparison.csv`.\n\n";
  // The paper's claims, measured on these rows (compare/analysis.h).
  const PaperAnalyses pa = AnalyseRows(rows, options.energy_figures);
  md << pa.markdown;
  for (auto& f : pa.figures) out.figures.push_back(f);
  md << provenance_md;
  out.agreement = {{"maps", jmaps}, {"analyses", pa.json}};
  out.markdown = md.str();
  out.summary = sum.str();
  return out;
}

}  // namespace selfright::compare
