// The report of a results folder: its maps' pairings, certainty, settings against settings,
// figures, the cells to explain and agreement.json (the maps, certainty and shifts it reads are
// maps.cpp and certainty.cpp; the rows, results.cpp).
#include "report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "agreement.h"
#include "analysis.h"
#include "format.h"
#include "model/engines.h"
#include "probabilities.h"
#include "results.h"
#include "svg.h"

namespace selfright::compare {

namespace {

/// An engine's attempt (and which rows): "whole", "single_stroke" or "prediction".
struct Side {
  std::string engine, attempt;
  bool operator<(const Side& o) const {
    return std::tie(engine, attempt) < std::tie(o.engine, o.attempt);
  }
  std::string Name() const {
    if (attempt == model::kPredictionAttempt) return engine + " Eq. 22 prediction";
    return engine + (attempt == model::kWholeAttempt ? " whole attempt" : " single stroke");
  }
};

/// The colour and marker of each engine in every figure (model/engines.h; a name no engine has
/// gets a colour of its own and the diamond).
std::string EngineColour(const std::string& e) {
  const model::EngineInfo* i = model::FindEngine(e);
  return i ? i->colour : "#7a3fb0";
}
std::string EngineShape(const std::string& e) {
  const model::EngineInfo* i = model::FindEngine(e);
  return i ? i->marker : "diamond";
}

nlohmann::json CountsJson(const CellCounts& c) {
  return {{"cells", c.cells},
          {"agree", c.both_succeed + c.both_fail},
          {"agreement", JsonNum(c.agreement())},
          {"kappa", JsonNum(c.kappa())},
          {"both_succeed", c.both_succeed},
          {"both_fail", c.both_fail},
          {"a_only", c.a_only},
          {"b_only", c.b_only}};
}

std::string Sig(double v) { return Fmt(v, 4, true); }

/// The items' texts joined by ", ".
template <typename Items, typename Text>
std::string Join(const Items& items, Text text) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + text(i);
  return s;
}

}  // namespace

namespace {

/// Two sides compared on every map: the template against each anchor, each anchor against each
/// other.
struct Pairing {
  std::string name;
  Side a, b;
};
using CertaintyGrid = std::vector<std::vector<CellCertainty>>;
using SideMaps = std::map<Side, OutcomeMap>;

/// What every section of a report reads (rows, maps, certainty, pairings) and what they write
/// (markdown, the terminal table, agreement.json, figures): one method per section, called in the
/// report's order by MakeReport.
struct ReportBuilder {
  ReportBuilder(const std::vector<ResultRow>& all_rows_in, const ReportContext& ctx_in);
  const CertaintyGrid* CertaintyOf(const std::string& attempt, const MapKey& k) const;
  void Header();
  void PhysicalValidity();
  void MapSection(const MapKey& where, const SideMaps& bys);
  void MapCertainty(const MapKey& where);
  std::string CertaintyBasis(const MapKey& where, nlohmann::json* j) const;
  void MapHops(const MapKey& where);
  void PairingRow(const MapKey& where, const SideMaps& bys, const Pairing& p,
                  const std::string& fig);
  nlohmann::json OffsetsJson(const Agreement& g, const std::vector<BoundaryPoint>& ab,
                             const std::vector<BoundaryPoint>& bb) const;
  nlohmann::json DisagreementsJson(const Agreement& g, const Pairing& p,
                                   const CertaintyGrid* cm) const;
  nlohmann::json RefinedJson(const MapKey& where, const Pairing& p,
                             const std::vector<BoundaryPoint>& ab, double* refined_mean) const;
  void OneEngineRows(const MapKey& where, const SideMaps& bys);
  void MapFigure(const MapKey& where, const SideMaps& bys, const std::string& att,
                 const std::string& fig, const std::string& where_text);
  std::vector<CellToExplain> DifferingCells(std::size_t* beyond_cap) const;
  void WhyTheyDiffer();
  void SettingsAgainstAnchors();
  void SettingsAgainstFirst();
  void SettingCurves(const std::string& e, const char* att, double phase, const std::string& s0,
                     const std::map<MapKey, OutcomeMap>& em);
  std::vector<double> AnchorUncertainty(const std::string& e, const char* att, const std::string& s,
                                        double phase, const OutcomeMap& m);
  BoundaryLine SettingShift(const std::string& e, const char* att, double phase,
                            const std::string& s0, const OutcomeMap& base, const std::string& s,
                            const OutcomeMap& m);
  void PhaseLegFigures();
  void EnergyCsv();
  ReportFiles Finish();

  const std::vector<ResultRow>& all_rows;
  const ReportContext& ctx;
  ReportFiles out;
  /// The engines' own settings (variant rows only decide certainty): `all_rows` itself when no
  /// variant ran, else the copy in `own`, so a large run's table is not held twice.
  std::vector<ResultRow> own;
  const std::vector<ResultRow>& rows;
  std::set<std::string> variant_names;
  std::set<double> phases;
  std::set<std::string> settings, attempts;
  std::vector<double> wv, lv;
  std::vector<std::string> engines, anchors;
  bool has_template = false;
  std::map<MapKey, SideMaps> maps;  ///< per (setting, phase) and side
  std::map<std::string, CertaintyMaps> certainty;
  std::map<std::string, std::size_t> setting_index;
  std::vector<Pairing> pairings;
  nlohmann::json jmaps = nlohmann::json::array(), jcert = nlohmann::json::array(),
                 jtips = nlohmann::json::array(), jset = nlohmann::json::array();
  std::ostringstream md, sum;
  std::string refused_line;  ///< the terminal's count of invalid anchor trials
  char line[512];
};

/// The rows of the engines' own settings when some rows are of a numerical variant; none (the
/// table itself is the answer) when no variant ran.
std::vector<ResultRow> OwnSettingsRows(const std::vector<ResultRow>& all) {
  std::vector<ResultRow> own;
  if (std::none_of(all.begin(), all.end(), [](const ResultRow& r) { return !r.variant.empty(); }))
    return own;
  for (const auto& r : all) {
    if (r.variant.empty()) own.push_back(r);
  }
  return own;
}

ReportBuilder::ReportBuilder(const std::vector<ResultRow>& all_rows_in, const ReportContext& ctx_in)
    : all_rows(all_rows_in),
      ctx(ctx_in),
      own(OwnSettingsRows(all_rows_in)),
      rows(std::any_of(all_rows_in.begin(), all_rows_in.end(),
                       [](const ResultRow& r) { return !r.variant.empty(); })
               ? own
               : all_rows_in) {
  std::set<double> wings, legs;
  for (const auto& r : all_rows) {
    if (!r.variant.empty()) variant_names.insert(r.engine + " " + r.variant);
  }
  for (const auto& r : rows) {
    settings.insert(r.setting);
    phases.insert(r.phase);
    wings.insert(r.wing_deg);
    legs.insert(r.leg_deg);
    attempts.insert(r.attempt);
  }
  wv.assign(wings.begin(), wings.end());
  lv.assign(legs.begin(), legs.end());
  engines = EnginesOf(rows);
  for (const std::string& e : engines) {
    if (IsAnchorName(e)) anchors.push_back(e);
  }
  has_template = std::find(engines.begin(), engines.end(), model::kTemplateName) != engines.end();
  // Maps per (setting, phase) and side.
  for (const std::string& e : engines) {
    for (const char* att :
         {model::kWholeAttempt, model::kSingleStrokeAttempt, model::kPredictionAttempt}) {
      for (auto& [where, m] : MapsOf(rows, e, att)) maps[where][Side{e, att}] = m;
    }
  }
  for (const char* att : {model::kWholeAttempt, model::kSingleStrokeAttempt})
    certainty[att] = Certainty(all_rows, att);
  for (const auto& s : settings) setting_index.emplace(s, setting_index.size());
  for (const std::string& an : anchors) {
    pairings.push_back({model::kWholeAttemptPairing,
                        {model::kTemplateName, model::kWholeAttempt},
                        {an, model::kWholeAttempt}});
    pairings.push_back({model::kSingleStrokePairing,
                        {model::kTemplateName, model::kSingleStrokeAttempt},
                        {an, model::kSingleStrokeAttempt}});
    pairings.push_back({model::kPredictionAttempt,
                        {model::kTemplateName, model::kPredictionAttempt},
                        {an, model::kSingleStrokeAttempt}});
  }
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    for (std::size_t j = i + 1; j < anchors.size(); ++j) {
      pairings.push_back({model::kWholeAttemptPairing,
                          {anchors[i], model::kWholeAttempt},
                          {anchors[j], model::kWholeAttempt}});
      pairings.push_back({model::kSingleStrokePairing,
                          {anchors[i], model::kSingleStrokeAttempt},
                          {anchors[j], model::kSingleStrokeAttempt}});
    }
  }
}

const CertaintyGrid* ReportBuilder::CertaintyOf(const std::string& attempt, const MapKey& k) const {
  const std::string a =
      attempt == model::kPredictionAttempt ? model::kSingleStrokeAttempt : attempt;
  auto it = certainty.at(a).find(k);
  return it == certainty.at(a).end() ? nullptr : &it->second;
}

/// The title, what ran, what certain means, and the terminal table's header.
void ReportBuilder::Header() {
  md << "# " << ctx.title << "\n\n";
  for (const std::string& h : ctx.header) md << h << "  \n";
  const auto same = [](const std::string& v) { return v; };
  const auto attempt_name = [](const std::string& a) {
    return a == model::kWholeAttempt ? std::string("whole attempt") : std::string("single stroke");
  };
  md << "\nEngines: " << Join(engines, same) << "; attempts: " << Join(attempts, attempt_name)
     << "; grid " << wv.size() << " wing x " << lv.size() << " leg amplitudes x " << phases.size()
     << " phases"
     << (settings.size() > 1 ? " x " + std::to_string(settings.size()) + " settings"
                             : std::string())
     << ".\n\n";
  md << "Success means the CoM passed over a wing tip before the wings started to close. A cell "
        "is *certain* where every anchor has a valid outcome, the anchors agree with each other, "
        "and each keeps its outcome under its numerical variants in this run ("
     << (variant_names.empty() ? std::string("none were run") : Join(variant_names, same))
     << "); elsewhere *uncertain*: no template-anchor difference there can be blamed on either. "
        "Boundary offset: B's boundary minus A's, in degrees of wing amplitude (positive: B needs "
        "more).\n\n";
  if (anchors.size() < 2 && variant_names.empty() && !anchors.empty()) {
    md << "With one anchor and no numerical variants, certainty is not established: every valid "
          "cell counts as certain.\n\n";
  }

  std::snprintf(line, sizeof line, "%-14s %-9s %-9s %-6s %6s %6s %6s %9s %7s %10s %8s %10s%s\n",
                "pairing", "A", "B", "phase", "cells", "A_succ", "B_succ", "agreement", "kappa",
                "offset_deg", "certain", "agr_certn", settings.size() > 1 ? "  setting" : "");
  sum << line;
}

/// How many anchor trials (variants included) each physical-validity check refused, per engine:
/// those trials are no outcome, so their cells are uncertain.
void ReportBuilder::PhysicalValidity() {
  if (anchors.empty()) return;
  std::map<std::string, std::map<std::string, std::size_t>> refused;  // check -> engine -> n
  std::map<std::string, std::size_t> trials, refused_of;              // per engine
  std::size_t total = 0, total_refused = 0;
  for (const ResultRow& r : all_rows) {
    if (!IsAnchorName(r.engine)) continue;
    ++trials[r.engine];
    ++total;
    if (r.outcome != model::OutcomeName(model::Outcome::kInvalid)) continue;
    ++refused[r.invalid_check.empty() ? std::string("unnamed") : std::string(r.invalid_check)]
             [r.engine];
    ++refused_of[r.engine];
    ++total_refused;
  }
  md << "## Physical validity\n\nEvery anchor trial is checked for energy it cannot have (the "
        "ground's contacts giving back more than they could store, friction doing net positive "
        "work, less energy than at rest when the wings stop, a stopping leg motor making energy; "
        "docs/anchor.md, \"Physical validity\"). A refused trial is no outcome: never a success "
        "or failure in a map, and its cell is uncertain. "
     << total_refused << " of " << total << " anchor trials (variants included) were refused.\n\n";
  nlohmann::json j = {{"anchor_trials", total}, {"refused", total_refused}};
  nlohmann::json by_check = nlohmann::json::object();
  md << "| check |";
  for (const std::string& a : anchors) md << " " << a << " |";
  md << "\n| --- |";
  for (std::size_t i = 0; i < anchors.size(); ++i) md << " ---: |";
  md << "\n";
  for (const std::string& check : model::NamesOf(model::kInvalidCheckNames)) {
    md << "| `" << check << "` |";
    for (const std::string& a : anchors) {
      const std::size_t n = refused.count(check) && refused[check].count(a) ? refused[check][a] : 0;
      md << " " << n << " |";
      by_check[check][a] = n;
    }
    md << "\n";
  }
  md << "| all refused (of the engine's trials) |";
  for (const std::string& a : anchors) md << " " << refused_of[a] << " of " << trials[a] << " |";
  md << "\n\n";
  j["by_check"] = by_check;
  out.agreement["invalid_trials"] = j;
  refused_line = "refused as invalid: " + std::to_string(total_refused) + " of " +
                 std::to_string(total) + " anchor trials (report.md, \"Physical validity\")\n";
}

/// One (setting, phase): its certainty, tip hops, pairing table and overlay figure.
void ReportBuilder::MapSection(const MapKey& where, const SideMaps& bys) {
  const double phase = where.second;
  const std::string& setting = where.first;
  const std::string tag =
      (settings.size() > 1 ? "s" + std::to_string(setting_index.at(setting)) + "_"
                           : std::string()) +
      "phase_" + Sig(phase);
  // One figure per attempt: the whole attempt's map, and the single stroke's with the Eq. 22
  // boundary (the paper's Fig. 7), so that no panel carries more than four boundary lines.
  std::vector<std::pair<std::string, std::string>> fig;  // attempt, file; whole first
  for (const char* att : {model::kWholeAttempt, model::kSingleStrokeAttempt}) {
    if (attempts.count(att))
      fig.emplace_back(
          att, "figures/" +
                   (std::string(att) == model::kWholeAttempt ? "" : std::string(att) + "_") + tag +
                   ".svg");
  }
  const auto fig_of = [&](const std::string& att) {
    const std::string a = att == model::kPredictionAttempt ? model::kSingleStrokeAttempt : att;
    for (const auto& [x, f] : fig) {
      if (x == a) return f;
    }
    return std::string();
  };
  const std::string where_text = "phase " + Sig(phase) + (setting.empty() ? "" : ", " + setting);
  md << "## " << where_text << "\n\n";
  MapCertainty(where);
  MapHops(where);
  for (const auto& [att, f] : fig) {
    md << "![" << where_text << ", "
       << (att == model::kWholeAttempt ? "whole attempt" : "single stroke") << "](" << f << ")\n\n";
  }
  md << "| A | B | cells | A successes | B successes | agreement | kappa | A only | B only | "
        "mean abs boundary offset (deg) | "
        "certain cells | agreement on certain | kappa on certain |\n| --- | --- | --- | --- | "
        "--- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  bool any_pairing = false;
  for (const Pairing& p : pairings) {
    if (!bys.count(p.a) || !bys.count(p.b)) continue;
    any_pairing = true;
    PairingRow(where, bys, p, fig_of(p.a.attempt));
  }
  if (!any_pairing) OneEngineRows(where, bys);
  md << "\n";
  for (const auto& [att, f] : fig) MapFigure(where, bys, att, f, where_text);
}

/// Every certain cell where the template's outcome differs from the anchors' (certain cells have
/// one anchor outcome), whole attempt first, maps in order; the first kWhyCap of them, the rest
/// counted in `beyond_cap`.
std::vector<CellToExplain> ReportBuilder::DifferingCells(std::size_t* beyond_cap) const {
  std::vector<CellToExplain> cells;
  *beyond_cap = 0;
  if (!has_template || anchors.empty()) return cells;
  // The cell index of each template row: (attempt, setting, phase, wing, leg) -> cell.
  std::map<std::tuple<std::string, std::string, double, double, double>, std::size_t> cell_of;
  for (const ResultRow& r : rows) {
    if (r.engine == model::kTemplateName)
      cell_of[{r.attempt, r.setting, r.phase, r.wing_deg, r.leg_deg}] = r.cell;
  }
  for (const char* att : {model::kWholeAttempt, model::kSingleStrokeAttempt}) {
    for (const auto& [where, bys] : maps) {
      const auto t = bys.find(Side{model::kTemplateName, att});
      const auto a = bys.find(Side{anchors[0], att});
      const CertaintyGrid* cm = CertaintyOf(att, where);
      if (t == bys.end() || a == bys.end() || !cm) continue;
      for (std::size_t l = 0; l < t->second.leg_deg.size(); ++l) {
        for (std::size_t w = 0; w < t->second.wing_deg.size(); ++w) {
          const int to = t->second.at(l, w), ao = a->second.at(l, w);
          if (!(*cm)[l][w].certain || to < 0 || ao < 0 || to == ao) continue;
          const auto it = cell_of.find(
              {att, where.first, where.second, t->second.wing_deg[w], t->second.leg_deg[l]});
          if (it == cell_of.end()) continue;
          if (cells.size() >= kWhyCap) {
            ++*beyond_cap;
            continue;
          }
          cells.push_back({it->second, att, where.first});
        }
      }
    }
  }
  return cells;
}

/// "Why they differ": every certain cell where the template's outcome differs from the anchors',
/// each with the explanation the application made of its trials, the causes counted.
void ReportBuilder::WhyTheyDiffer() {
  if (!ctx.explained || !has_template || anchors.empty()) return;
  std::size_t beyond_cap = 0;
  const std::vector<CellToExplain> cells = DifferingCells(&beyond_cap);
  if (ctx.explanations.size() != cells.size())
    throw std::logic_error("the report was handed " + std::to_string(ctx.explanations.size()) +
                           " explanations for " + std::to_string(cells.size()) + " cells");
  nlohmann::json jwhy = nlohmann::json::array();
  std::map<std::string, int> causes;
  // Per counterfactual setting of the template ("template.pivot_impulse_rule = paper_pivot"): the
  // cells whose difference from every differing anchor it removes.
  std::map<std::string, int> removed_by;
  int confirmed_cells = 0;
  std::string lines;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const CellExplanation& e = ctx.explanations[i];
    if (e.at.cell != cells[i].cell || e.at.attempt != cells[i].attempt)
      throw std::logic_error("explanation " + std::to_string(i) + " is of another cell");
    ++causes[e.cause];
    std::map<std::string, int> confirms;
    int differing = 0;
    bool all_confirmed = true;
    for (const auto& c : e.json.value("comparisons", nlohmann::json::array())) {
      if (!c.value("differs", false)) continue;
      ++differing;
      all_confirmed = all_confirmed && !c["confirmed_by"].is_null();
      for (const auto& t : c.value("counterfactuals", nlohmann::json::array())) {
        if (t["engine"] == model::kTemplateName && t["confirms"].get<bool>())
          ++confirms[t["key"].get<std::string>() + " = " + t["value"].get<std::string>()];
      }
    }
    for (const auto& [what, n] : confirms) {
      if (n == differing) ++removed_by[what];
    }
    confirmed_cells += differing > 0 && all_confirmed;
    lines += "- " + e.line + "\n";
    nlohmann::json j = e.json;
    j["cell"] = e.at.cell;
    j["setting"] = cells[i].setting;
    jwhy.push_back(j);
  }
  out.agreement["why_they_differ"] = jwhy;
  md << "## Why they differ\n\nEvery certain cell where the template's outcome differs from the "
        "anchors', its trials run again by `selfright explain` (docs/compare.md, \"Why they "
        "differ\": the causes and how each is decided). ";
  if (jwhy.empty()) {
    md << "There is none.\n\n";
    return;
  }
  std::string counted;
  for (const auto& [c, n] : causes)
    counted += (counted.empty() ? "" : ", ") + c + " " + std::to_string(n);
  md << jwhy.size() << " cells; causes: " << counted
     << ". Each cause is a hypothesis until a "
        "rerun without it removes the difference (the counterfactuals, docs/compare.md): "
     << confirmed_cells << " of " << jwhy.size() << " cells have every difference confirmed";
  nlohmann::json jremoved = nlohmann::json::object();
  std::string removed;
  for (const auto& [what, n] : removed_by) {
    removed += (removed.empty() ? "" : ", ") + what + " removes " + std::to_string(n);
    jremoved[what] = n;
  }
  out.agreement["differences_removed_by_template_setting"] = jremoved;
  md << (removed.empty() ? std::string("; no other template setting removes any")
                         : "; of the differences, the template under " + removed)
     << ".";
  if (beyond_cap > 0)
    md << " " << beyond_cap << " more cells differ; only the first " << kWhyCap
       << " are explained (`selfright explain` takes any of them).";
  md << "\n\n" << lines << "\n";
  sum << "why they differ: " << jwhy.size() << " certain cells (" << counted << ")\n";
}

/// What certainty rests on for one map: the anchors that ran on it and each one's numerical
/// variants. One anchor alone cannot be checked against another, so the report says so.
std::string ReportBuilder::CertaintyBasis(const MapKey& where, nlohmann::json* j) const {
  std::vector<std::string> here;
  std::map<std::string, std::set<std::string>> vars;
  for (const auto& r : all_rows) {
    if (!IsAnchorName(r.engine) || r.setting != where.first || r.phase != where.second) continue;
    if (std::find(here.begin(), here.end(), r.engine) == here.end()) here.push_back(r.engine);
    if (!r.variant.empty()) vars[r.engine].insert(r.variant);
  }
  std::sort(here.begin(), here.end());
  std::string text;
  nlohmann::json ja = nlohmann::json::array();
  for (const std::string& a : here) {
    const auto& v = vars[a];
    text += (text.empty() ? "" : " and ") + a + " (" +
            (v.empty() ? std::string("no variants")
                       : std::string(v.size() == 1 ? "variant " : "variants ") +
                             Join(v, [](const std::string& x) { return x; })) +
            ")";
    ja.push_back({{"anchor", a}, {"variants", std::vector<std::string>(v.begin(), v.end())}});
  }
  *j = ja;
  if (here.empty()) return "";
  std::string line_md = "Certainty on this map rests on " + text + ".";
  if (here.size() == 1) {
    line_md +=
        vars[here[0]].empty()
            ? " **One anchor without variants: certainty is not established here; every valid "
              "cell counts as certain.**"
            : " **One anchor alone defines it: its cells are not checked against a second "
              "engine, so \"agreement on certain cells\" here is not comparable with a map "
              "whose certainty two anchors define.**";
  }
  return line_md + "\n\n";
}

/// Certainty of one map, per attempt.
void ReportBuilder::MapCertainty(const MapKey& where) {
  const double phase = where.second;
  const std::string& setting = where.first;
  nlohmann::json basis;
  md << CertaintyBasis(where, &basis);
  // Certainty of this map, per attempt.
  for (const char* att : {model::kWholeAttempt, model::kSingleStrokeAttempt}) {
    const auto* cm = CertaintyOf(att, where);
    if (!cm || anchors.empty()) continue;
    std::size_t n_certain = 0, n = 0;
    nlohmann::json unc = nlohmann::json::array();
    std::string listing;
    for (std::size_t l = 0; l < lv.size(); ++l) {
      for (std::size_t w = 0; w < wv.size(); ++w) {
        ++n;
        if ((*cm)[l][w].certain) {
          ++n_certain;
          continue;
        }
        unc.push_back({{"wing_amplitude_deg", wv[w]},
                       {"leg_amplitude_deg", lv[l]},
                       {"why", (*cm)[l][w].why}});
        if (unc.size() <= 12)
          listing += (listing.empty() ? "" : ", ") + std::string("(") + Sig(wv[w]) + ", " +
                     Sig(lv[l]) + ": " + (*cm)[l][w].why + ")";
      }
    }
    jcert.push_back({{"setting", setting},
                     {"phase", phase},
                     {"attempt", att},
                     {"defined_by", basis},
                     {"cells", n},
                     {"certain", n_certain},
                     {"uncertain", n - n_certain},
                     {"uncertain_cells", unc}});
    md << "Certain cells, "
       << (std::string(att) == model::kWholeAttempt ? "whole attempt" : "single stroke") << ": **"
       << n_certain << " of " << n << "**"
       << (listing.empty()
               ? ""
               : "; uncertain (wing, leg deg): " + listing + (unc.size() > 12 ? ", ..." : ""))
       << ".\n\n";
  }
}

void ReportBuilder::MapHops(const MapKey& where) {
  const double phase = where.second;
  const std::string& setting = where.first;
  // How much each anchor's sliding tips hopped on this map (docs/anchor.md: MuJoCo's convex
  // contact lifts a sliding tip; Coulomb friction does not), beside the certainty it bears on.
  std::string hops;
  nlohmann::json jhops = nlohmann::json::object();
  for (const std::string& an : anchors) {
    std::vector<double> v;
    for (const auto& r : rows) {
      if (r.engine == an && r.setting == setting && r.phase == phase && !std::isnan(r.tip_liftoffs))
        v.push_back(r.tip_liftoffs);
    }
    if (v.empty()) continue;
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    const double median = Median(v);
    hops +=
        (hops.empty() ? "" : "; ") + an + " " + Sig(*lo) + " / " + Sig(median) + " / " + Sig(*hi);
    jhops[an] = {{"trials", v.size()}, {"min", *lo}, {"median", median}, {"max", *hi}};
  }
  if (!hops.empty()) {
    md << "Wing-tip lift-offs while the wings open, per trial (min / median / max): " << hops
       << ".\n\n";
    jtips.push_back({{"setting", setting}, {"phase", phase}, {"engines", jhops}});
  }
}

/// The boundary offset of each leg amplitude, with both boundaries.
nlohmann::json ReportBuilder::OffsetsJson(const Agreement& g, const std::vector<BoundaryPoint>& ab,
                                          const std::vector<BoundaryPoint>& bb) const {
  nlohmann::json offs = nlohmann::json::array();
  for (std::size_t l = 0; l < lv.size(); ++l) {
    offs.push_back({{"leg_amplitude_deg", lv[l]},
                    {"offset_deg", JsonNum(g.boundary_offset_deg[l])},
                    {"a_boundary_deg", JsonNum(ab[l].wing_deg)},
                    {"a_boundary", ab[l].kind},
                    {"b_boundary_deg", JsonNum(bb[l].wing_deg)},
                    {"b_boundary", bb[l].kind}});
  }
  return offs;
}

/// The cells where A and B differ, each marked certain or not.
nlohmann::json ReportBuilder::DisagreementsJson(const Agreement& g, const Pairing& p,
                                                const CertaintyGrid* cm) const {
  nlohmann::json dis = nlohmann::json::array();
  for (const auto& d : g.disagreements) {
    const auto li =
        static_cast<std::size_t>(std::lower_bound(lv.begin(), lv.end(), d.leg_deg) - lv.begin());
    const auto wi =
        static_cast<std::size_t>(std::lower_bound(wv.begin(), wv.end(), d.wing_deg) - wv.begin());
    const bool certain = cm && (*cm)[li][wi].certain;
    dis.push_back({{"wing_amplitude_deg", d.wing_deg},
                   {"leg_amplitude_deg", d.leg_deg},
                   {"succeeds_in", d.a_success ? p.a.engine : p.b.engine},
                   {"certain", certain},
                   {"distance_from_a_boundary_deg", JsonNum(d.distance_deg)}});
  }
  return dis;
}

/// B's boundary refined by bisection along wing amplitude, when the run asked for it (null when
/// not), and its mean |offset| from A's grid boundary in `mean` (NaN when no row has both).
nlohmann::json ReportBuilder::RefinedJson(const MapKey& where, const Pairing& p,
                                          const std::vector<BoundaryPoint>& ab,
                                          double* refined_mean) const {
  nlohmann::json refined_json = nullptr;
  if (auto it = ctx.refined.find({where, p.b.engine + "/" + p.b.attempt});
      it != ctx.refined.end()) {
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
      refined_json.push_back({{"leg_amplitude_deg", lv[l]},
                              {"b_boundary_deg", JsonNum(rb.wing_deg)},
                              {"b_boundary", rb.kind},
                              {"offset_deg", JsonNum(off)}});
    }
    if (cnt > 0) *refined_mean = rsum / cnt;
  }
  return refined_json;
}

/// One pairing on one map: the report's row, the terminal's row and agreement.json's entry.
void ReportBuilder::PairingRow(const MapKey& where, const SideMaps& bys, const Pairing& p,
                               const std::string& fig) {
  const double phase = where.second;
  const std::string& setting = where.first;
  const OutcomeMap& a = bys.at(p.a);
  const OutcomeMap& b = bys.at(p.b);
  const auto ab = p.a.attempt == model::kPredictionAttempt ? MarginBoundary(a) : OutcomeBoundary(a);
  const auto bb = OutcomeBoundary(b);
  const Agreement g = Compare(a, b, ab, bb);
  const auto* cm = CertaintyOf(p.b.attempt, where);
  const CellCounts all = CountOn(a, b, nullptr), cert = CountOn(a, b, cm);
  const nlohmann::json offs = OffsetsJson(g, ab, bb);
  const nlohmann::json dis = DisagreementsJson(g, p, cm);
  // Refined boundary of B (bisection along wing amplitude), when the run asked for it.
  double refined_mean = kNaN;
  const nlohmann::json refined_json = RefinedJson(where, p, ab, &refined_mean);
  const std::size_t as = all.both_succeed + all.a_only, bs = all.both_succeed + all.b_only;
  jmaps.push_back({{"phase", phase},
                   {"setting", setting},
                   {"pairing", p.name},
                   {"a", {{"engine", p.a.engine}, {"attempt", p.a.attempt}}},
                   {"b", {{"engine", p.b.engine}, {"attempt", p.b.attempt}}},
                   {"description", p.a.Name() + " vs " + p.b.Name()},
                   {"cells", all.cells},
                   {"agree", all.both_succeed + all.both_fail},
                   {"agreement", JsonNum(all.agreement())},
                   {"kappa", JsonNum(all.kappa())},
                   {"both_succeed", all.both_succeed},
                   {"both_fail", all.both_fail},
                   {"a_only", all.a_only},
                   {"b_only", all.b_only},
                   {"a_successes", as},
                   {"b_successes", bs},
                   {"certain", CountsJson(cert)},
                   {"uncertain_cells", all.cells - cert.cells},
                   {"boundary_offset_deg", offs},
                   {"mean_abs_boundary_offset_deg", JsonNum(g.mean_abs_offset_deg)},
                   {"disagreements", dis},
                   {"refined_boundary_offset_deg", refined_json},
                   {"refined_mean_abs_boundary_offset_deg", JsonNum(refined_mean)},
                   {"figure", fig}});
  md << "| " << p.a.Name() << " | " << p.b.Name() << " | " << all.cells << " | " << as << " | "
     << bs << " | " << Fmt(all.agreement()) << " | " << Fmt(all.kappa()) << " | " << all.a_only
     << " | " << all.b_only << " | " << Fmt(g.mean_abs_offset_deg, 2) << " | " << cert.cells
     << " | " << Fmt(cert.agreement()) << " | " << Fmt(cert.kappa()) << " |\n";
  std::snprintf(
      line, sizeof line, "%-14s %-9s %-9s %-6s %6zu %6zu %6zu %9s %7s %10s %8zu %10s%s\n",
      p.name.c_str(), (p.a.engine + (p.a.attempt == model::kPredictionAttempt ? "*" : "")).c_str(),
      p.b.engine.c_str(), Sig(phase).c_str(), all.cells, as, bs, Fmt(all.agreement()).c_str(),
      Fmt(all.kappa()).c_str(), Fmt(g.mean_abs_offset_deg, 2).c_str(), cert.cells,
      Fmt(cert.agreement()).c_str(), settings.size() > 1 ? ("  " + setting).c_str() : "");
  sum << line;
}

/// One engine only: its own maps, so the table is never empty.
void ReportBuilder::OneEngineRows(const MapKey& where, const SideMaps& bys) {
  const double phase = where.second;
  const std::string& setting = where.first;
  for (const auto& [side, m] : bys) {
    std::size_t s = 0, n = 0;
    for (const auto& row : m.outcome) {
      for (int o : row) {
        n += o >= 0;
        s += o == 1;
      }
    }
    md << "| " << side.Name() << " | - | " << n << " | " << s
       << " | - | - | - | - | - | - | - | - | - |\n";
    std::snprintf(
        line, sizeof line, "%-14s %-9s %-9s %-6s %6zu %6zu %6s %9s %7s %10s %8s %10s%s\n",
        side.attempt == model::kWholeAttempt ? model::kWholeAttemptPairing : side.attempt.c_str(),
        side.engine.c_str(), "-", Sig(phase).c_str(), n, s, "-", "-", "-", "-", "-", "-",
        settings.size() > 1 ? ("  " + setting).c_str() : "");
    sum << line;
  }
}

void ReportBuilder::MapFigure(const MapKey& where, const SideMaps& bys, const std::string& att,
                              const std::string& fig, const std::string& where_text) {
  // One attempt's figure: the template's margin as a heatmap (Eq. 22, the same budget for both
  // attempts), every engine's outcomes as markers, every engine's boundary (and, for the single
  // stroke, the Eq. 22 boundary), that attempt's uncertain cells hatched.
  const std::string att_name = att == model::kWholeAttempt ? "whole attempt" : "single stroke";
  OverlaySpec spec;
  spec.wing_deg = wv;
  spec.leg_deg = lv;
  const Side heat_side = has_template
                             ? Side{model::kTemplateName, att}
                             : Side{anchors.empty() ? engines.front() : anchors.front(), att};
  if (bys.count(heat_side)) {
    spec.has_heat = true;
    spec.heat = bys.at(heat_side).margin;
    spec.heat_label = heat_side.engine + " E_cum - E_barrier (mJ)";
  }
  for (const std::string& e : engines) {
    const Side s{e, att};
    if (bys.count(s)) spec.markers.push_back({e, EngineShape(e), bys.at(s)});
  }
  if (has_template && att == model::kSingleStrokeAttempt &&
      bys.count(Side{model::kTemplateName, model::kPredictionAttempt})) {
    spec.lines.push_back(
        {"template Eq. 22 (margin = 0)", "#9a9a9a", false,
         MarginBoundary(bys.at(Side{model::kTemplateName, model::kPredictionAttempt}))});
  }
  for (const std::string& e : engines) {
    const Side s{e, att};
    if (bys.count(s))
      spec.lines.push_back({e + " boundary", EngineColour(e), false, OutcomeBoundary(bys.at(s))});
  }
  if (const auto* cm = CertaintyOf(att, where);
      cm && (anchors.size() > 1 || !variant_names.empty())) {
    spec.uncertain.assign(lv.size(), std::vector<bool>(wv.size(), false));
    for (std::size_t l = 0; l < lv.size(); ++l) {
      for (std::size_t w = 0; w < wv.size(); ++w) spec.uncertain[l][w] = !(*cm)[l][w].certain;
    }
    spec.uncertain_label = "uncertain cell";
  }
  spec.title = where_text + ", " + att_name + ": outcomes and boundaries" +
               (spec.has_heat ? " over the " + heat_side.engine + " margin" : "");
  out.figures.push_back({fig, OverlaySvg(spec, ctx.style)});
}

/// With several settings: each one's agreement with each anchor, summed over its maps, on the
/// certain cells (which setting of the template the anchors support).
void ReportBuilder::SettingsAgainstAnchors() {
  if (settings.size() <= 1 || !has_template || anchors.empty()) return;
  {
    struct Sum {
      std::size_t cells = 0, agree = 0, all_cells = 0, all_agree = 0;
    };
    std::map<std::tuple<std::string, std::string, std::string>, Sum>
        sums;  // setting, pairing, anchor
    for (const auto& m : jmaps) {
      if (m["a"]["engine"] != model::kTemplateName) continue;
      Sum& x = sums[{m["setting"].get<std::string>(), m["pairing"].get<std::string>(),
                     m["b"]["engine"].get<std::string>()}];
      x.cells += m["certain"]["cells"].get<std::size_t>();
      x.agree += m["certain"]["agree"].get<std::size_t>();
      x.all_cells += m["cells"].get<std::size_t>();
      x.all_agree += m["agree"].get<std::size_t>();
    }
    md << "## Settings against the anchors\n\nThe template under each setting against each anchor, "
          "every map of the run summed: "
          "agreeing cells among the certain ones (and among all).\n\n| setting | pairing | anchor "
          "| agree on certain cells | "
          "agreement on certain | agree on all cells |\n| --- | --- | --- | --- | --- | --- |\n";
    nlohmann::json js = nlohmann::json::array();
    for (const auto& [k, x] : sums) {
      const auto& [setting, pairing, anchor] = k;
      md << "| " << (setting.empty() ? "-" : setting) << " | " << pairing << " | " << anchor
         << " | " << x.agree << " of " << x.cells << " | "
         << Fmt(x.cells ? static_cast<double>(x.agree) / static_cast<double>(x.cells) : kNaN)
         << " | " << x.all_agree << " of " << x.all_cells << " |\n";
      js.push_back({{"setting", setting},
                    {"pairing", pairing},
                    {"anchor", anchor},
                    {"certain_cells", x.cells},
                    {"certain_agree", x.agree},
                    {"cells", x.all_cells},
                    {"agree", x.all_agree}});
    }
    md << "\n";
    out.agreement["settings_against_anchors"] = js;
  }
}

/// Settings against the first setting ([grid.sweep]), per engine, attempt and phase: the signed
/// boundary shift per leg amplitude, cells gained and lost, against the anchors' numerical
/// uncertainty (the largest shift any variant of that anchor shows at that leg amplitude).
void ReportBuilder::SettingsAgainstFirst() {
  if (settings.size() <= 1) return;
  const std::string s0 = *settings.begin();
  md << "## Settings against " << (s0.empty() ? "-" : s0)
     << "\n\nSigned boundary shift of each setting against the first, in "
        "degrees of wing amplitude (positive: the setting needs more), with the cells it gains "
        "and loses. For an anchor, a "
        "shift is *beyond its numerical uncertainty* when it exceeds the largest shift of that "
        "anchor's own numerical variants "
        "at the same leg amplitude and setting (none run: not judged).\n\n";
  for (const std::string& e : engines) {
    for (const char* att :
         {model::kWholeAttempt, model::kSingleStrokeAttempt, model::kPredictionAttempt}) {
      if (std::string(att) == model::kPredictionAttempt && e != model::kTemplateName) continue;
      const auto em = MapsOf(rows, e, att);
      std::set<double> ph;
      for (const auto& [k, m] : em) ph.insert(k.second);
      for (double phase : ph) {
        if (em.count({s0, phase})) SettingCurves(e, att, phase, s0, em);
      }
    }
  }
}

/// One engine, attempt and phase: each setting's shift against the first, and their figure.
void ReportBuilder::SettingCurves(const std::string& e, const char* att, double phase,
                                  const std::string& s0, const std::map<MapKey, OutcomeMap>& em) {
  const OutcomeMap& base = em.at({s0, phase});
  // Drawn as the maps are (wing amplitude across, leg amplitude up), one boundary per setting.
  OverlaySpec spec;
  spec.wing_deg = wv;
  spec.leg_deg = lv;
  for (const std::string& s : settings) {
    if (!em.count({s, phase})) continue;
    spec.lines.push_back(SettingShift(e, att, phase, s0, base, s, em.at({s, phase})));
  }
  static const char* kPalette[] = {"black", "#e08000", "#2a7f3f", "#1f4e9e", "#b0263a", "#7a3fb0"};
  for (std::size_t i = 0; i < spec.lines.size(); ++i) {
    spec.lines[i].colour = kPalette[i % 6];
    spec.lines[i].dashed = i >= 6;
  }
  spec.title = Side{e, att}.Name() + " boundary per setting, phase " + Sig(phase);
  const std::string f = "figures/settings_" + e + "_" + att + "_phase_" + Sig(phase) + ".svg";
  out.figures.push_back({f, OverlaySvg(spec, ctx.style)});
  md << "![" << Side{e, att}.Name() << " boundary per setting, phase " << Sig(phase) << "](" << f
     << ")\n\n";
}

/// The anchor's own numerical uncertainty at this setting and phase, per leg: the largest shift
/// any of its variants shows (NaN where none ran).
std::vector<double> ReportBuilder::AnchorUncertainty(const std::string& e, const char* att,
                                                     const std::string& s, double phase,
                                                     const OutcomeMap& m) {
  std::vector<double> unc(lv.size(), kNaN);
  if (IsAnchorName(e)) {
    std::set<std::string> vs;
    for (const auto& r : all_rows) {
      if (r.engine == e && !r.variant.empty()) vs.insert(r.variant);
    }
    for (const std::string& v : vs) {
      const auto vm = MapsOf(all_rows, e, att, v);
      if (!vm.count({s, phase})) continue;
      const auto vb = OutcomeBoundary(vm.at({s, phase})), mb = OutcomeBoundary(m);
      for (std::size_t l = 0; l < lv.size(); ++l) {
        const double d = vb[l].kind == "crossing" && mb[l].kind == "crossing"
                             ? std::abs(vb[l].wing_deg - mb[l].wing_deg)
                         : vb[l].kind == mb[l].kind ? 0.0
                                                    : kNaN;
        unc[l] = std::isnan(unc[l]) ? d : std::max(unc[l], d);
      }
    }
  }
  return unc;
}

/// One setting against the first: its rows of the report and of agreement.json, and its curve.
BoundaryLine ReportBuilder::SettingShift(const std::string& e, const char* att, double phase,
                                         const std::string& s0, const OutcomeMap& base,
                                         const std::string& s, const OutcomeMap& m) {
  const bool from_margin = std::string(att) == model::kPredictionAttempt;
  const auto shifts = BoundaryShifts(base, m, from_margin, from_margin);
  const std::vector<double> unc = AnchorUncertainty(e, att, s, phase, m);
  nlohmann::json jrows = nlohmann::json::array();
  if (s != s0) {
    md << "### " << Side{e, att}.Name() << ", phase " << Sig(phase) << ": " << s << " against "
       << (s0.empty() ? "-" : s0) << "\n\n| leg amplitude (deg) | boundary " << s0
       << " (deg) | boundary " << s
       << " (deg) | shift (deg) | gained | lost | "
          "anchor's numerical uncertainty (deg) | beyond it |\n| --- | --- | --- | --- | "
          "--- | --- | --- | --- |\n";
  }
  for (std::size_t l = 0; l < shifts.size(); ++l) {
    const auto& r = shifts[l];
    const bool judged = IsAnchorName(e) && !std::isnan(unc[l]) && !std::isnan(r.shift_deg);
    const bool beyond = judged && std::abs(r.shift_deg) > unc[l];
    jrows.push_back(
        {{"leg_amplitude_deg", r.leg_deg},
         {"base_boundary_deg", JsonNum(r.a.wing_deg)},
         {"base_boundary", r.a.kind},
         {"boundary_deg", JsonNum(r.b.wing_deg)},
         {"boundary", r.b.kind},
         {"shift_deg", JsonNum(r.shift_deg)},
         {"gained", r.gained},
         {"lost", r.lost},
         {"numerical_uncertainty_deg", JsonNum(unc[l])},
         {"beyond_uncertainty", judged ? nlohmann::json(beyond) : nlohmann::json(nullptr)}});
    if (s != s0) {
      const auto bnd = [](const BoundaryPoint& p) {
        return p.kind == "crossing" ? Fmt(p.wing_deg, 2) : p.kind;
      };
      md << "| " << Sig(r.leg_deg) << " | " << bnd(r.a) << " | " << bnd(r.b) << " | "
         << (std::isnan(r.shift_deg) ? std::string("n/a")
                                     : (r.shift_deg >= 0 ? "+" : "") + Fmt(r.shift_deg, 2))
         << " | " << r.gained << " | " << r.lost << " | "
         << (IsAnchorName(e) ? Fmt(unc[l], 2) : std::string("-")) << " | "
         << (judged ? (beyond ? "yes" : "no") : "-") << " |\n";
    }
  }
  if (s != s0) md << "\n";
  jset.push_back({{"engine", e},
                  {"attempt", att},
                  {"phase", phase},
                  {"base_setting", s0},
                  {"setting", s},
                  {"rows", jrows}});
  return BoundaryLine{s.empty() ? "-" : s, "", false,
                      from_margin ? MarginBoundary(m) : OutcomeBoundary(m)};
}

/// Phase x leg amplitude maps (Fig. 1F layout) when the grid has several phases.
void ReportBuilder::PhaseLegFigures() {
  if (phases.size() < 3 || settings.size() != 1) return;
  {
    const std::string only = *settings.begin();
    const std::vector<double> pv(phases.begin(), phases.end());
    const std::size_t w_mid = wv.size() / 2;
    for (const std::string& eng : engines) {
      std::vector<std::vector<int>> o(lv.size(), std::vector<int>(pv.size(), -1));
      bool any = false;
      for (std::size_t i = 0; i < pv.size(); ++i) {
        const auto& bys = maps[MapKey{only, pv[i]}];
        const Side k{eng, model::kWholeAttempt};
        if (!bys.count(k)) continue;
        any = true;
        for (std::size_t l = 0; l < lv.size(); ++l) o[l][i] = bys.at(k).outcome[l][w_mid];
      }
      if (!any) continue;
      const std::string fig = "figures/phase_leg_" + eng + ".svg";
      out.figures.push_back(
          {fig, OutcomeGridSvg(
                    eng + " whole-attempt outcomes at wing amplitude " + Sig(wv[w_mid]) + " deg",
                    "phase", pv, "leg oscillation amplitude (deg)", lv, o, ctx.style)});
      md << "## Phase x leg amplitude (" << eng << ")\n\n![" << eng << "](" << fig << ")\n\n";
    }
  }
}

/// Energy terms of the whole attempt per cell, one column per engine (its own settings).
void ReportBuilder::EnergyCsv() {
  std::ostringstream ecsv;
  ecsv << "cell_index,setting,phase,wing_amplitude_deg,leg_amplitude_deg";
  for (const std::string& e : engines)
    ecsv << "," << e << "_W_wing_J," << e << "_W_leg_J," << e << "_E_collision_J";
  ecsv << "\n";
  std::map<std::size_t, std::map<std::string, const ResultRow*>> per_cell;
  for (const auto& r : rows) {
    if (r.attempt == model::kWholeAttempt) per_cell[r.cell][r.engine] = &r;
  }
  for (const auto& [cell, byeng] : per_cell) {
    const ResultRow& any = *byeng.begin()->second;
    const std::string setting = CsvName(any.setting);
    ecsv << cell << ","
         << (setting.find_first_of(",\"") == std::string::npos ? setting : "\"" + setting + "\"")
         << "," << any.phase << "," << any.wing_deg << "," << any.leg_deg;
    for (const std::string& e : engines) {
      auto it = byeng.find(e);
      if (it == byeng.end())
        ecsv << ",,,";
      else
        ecsv << "," << it->second->W_wing_J << "," << it->second->W_leg_J << ","
             << it->second->E_collision_J;
    }
    ecsv << "\n";
  }
  out.energy_csv = ecsv.str();
  if (!per_cell.empty())
    md << "Per-cell energy terms of every engine's whole attempt (W_wing, W_leg, E_collision): "
          "`energy_comparison.csv`.\n\n";
}

/// The paper's claims measured on these rows (compare/analysis.h), provenance, and the files.
ReportFiles ReportBuilder::Finish() {
  const PaperAnalyses pa = AnalyseRows(rows, ctx.energy_figures);
  md << pa.markdown;
  for (auto& f : pa.figures) out.figures.push_back(f);
  md << ctx.provenance_md;
  out.agreement["maps"] = jmaps;
  out.agreement["certainty"] = jcert;
  out.agreement["wing_tip_liftoffs_before_wing_stop"] = jtips;
  out.agreement["settings"] = jset;
  out.agreement["analyses"] = pa.json;
  out.markdown = md.str();
  // Under the terminal table: what its `certain` columns rest on.
  sum << refused_line;
  if (!anchors.empty()) {
    const auto same = [](const std::string& v) { return v; };
    const std::string vars =
        variant_names.empty() ? std::string("none were run") : Join(variant_names, same);
    if (anchors.size() > 1)
      sum << "certain: the anchors (" << Join(anchors, same)
          << ") agree and keep their outcomes under their numerical variants (" << vars << ")\n";
    else if (variant_names.empty())
      sum << "certain: not established (one anchor, " << anchors[0]
          << ", and no numerical variants): every valid cell counts as certain\n";
    else
      sum << "certain: one anchor alone (" << anchors[0]
          << ") defines it, under its numerical variants (" << vars
          << "); not comparable with a run whose certainty two anchors define\n";
  }
  out.summary = sum.str();
  return out;
}

}  // namespace

std::vector<CellToExplain> CellsToExplain(const std::vector<ResultRow>& rows) {
  const ReportContext none;
  std::size_t beyond_cap = 0;
  return ReportBuilder(rows, none).DifferingCells(&beyond_cap);
}

namespace {

/// A run of repeated attempts alone: its header, the repeated attempts' sections and the
/// provenance (no map, pairing or paper analysis reads a repeated trial).
ReportFiles RepeatedOnlyReport(const std::vector<ResultRow>& rows, const ReportContext& ctx) {
  std::set<std::string> engines;
  std::set<double> wings, legs, phases;
  for (const ResultRow& r : rows) {
    engines.insert(r.engine);
    wings.insert(r.wing_deg);
    legs.insert(r.leg_deg);
    phases.insert(r.phase);
  }
  std::ostringstream md;
  md << "# " << ctx.title << "\n\n";
  for (const std::string& h : ctx.header) md << h << "  \n";
  md << "\nEngines: " << Join(engines, [](const std::string& e) { return e; })
     << "; attempts: repeated only; grid " << wings.size() << " wing x " << legs.size()
     << " leg amplitudes x " << phases.size() << " phases.\n";
  const RepeatedReport rep = RepeatedSection(rows, ctx.measured, ctx.measured_file, ctx.style);
  md << rep.markdown << ctx.provenance_md;
  ReportFiles out;
  out.markdown = md.str();
  out.figures = rep.figures;
  out.agreement["maps"] = nlohmann::json::array();  // no single-attempt map ran
  out.agreement["repeated"] = rep.json;
  out.probabilities_csv = rep.probabilities_csv;
  out.measured_csv = rep.measured_csv;
  out.summary = rep.summary;
  return out;
}

}  // namespace

ReportFiles MakeReport(const std::vector<ResultRow>& all_rows, const ReportContext& ctx) {
  // Repeated attempts have many rows per cell (one per replicate): they are compared by their
  // probabilities, and the maps, pairings and analyses read the single attempts alone.
  const bool repeated = std::any_of(all_rows.begin(), all_rows.end(), [](const ResultRow& r) {
    return r.attempt == model::kRepeatedAttempt;
  });
  std::vector<ResultRow> single;
  if (repeated) {
    std::copy_if(all_rows.begin(), all_rows.end(), std::back_inserter(single),
                 [](const ResultRow& r) { return r.attempt != model::kRepeatedAttempt; });
  }
  if (repeated && single.empty()) return RepeatedOnlyReport(all_rows, ctx);
  ReportBuilder b(repeated ? single : all_rows, ctx);
  b.Header();
  b.PhysicalValidity();
  for (const auto& [where, bys] : b.maps) b.MapSection(where, bys);
  b.WhyTheyDiffer();
  b.SettingsAgainstAnchors();
  b.SettingsAgainstFirst();
  b.PhaseLegFigures();
  b.EnergyCsv();
  if (!repeated) return b.Finish();
  const RepeatedReport rep = RepeatedSection(all_rows, ctx.measured, ctx.measured_file, ctx.style);
  b.md << rep.markdown;
  b.sum << rep.summary;
  for (const auto& f : rep.figures) b.out.figures.push_back(f);
  ReportFiles files = b.Finish();
  files.agreement["repeated"] = rep.json;
  files.probabilities_csv = rep.probabilities_csv;
  files.measured_csv = rep.measured_csv;
  return files;
}

}  // namespace selfright::compare
