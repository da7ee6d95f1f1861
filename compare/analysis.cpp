// The paper's claims measured on a results table.
#include "analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "agreement.h"
#include "format.h"
#include "model/vocabulary.h"
#include "svg.h"

namespace selfright::compare {

namespace {

using Group = std::tuple<std::string, std::string, std::string>;  // setting, engine, attempt

bool Valid(const ResultRow& r) {
  return r.outcome == "success" || r.outcome == "failure" || r.outcome == "success_while_closing";
}

/// Energies closer than this are equal when ranking phases and counting "good > bad": far above
/// the integrators' round-off (mirror-image phases, p and p + 0.5, differ by ~1e-12 J), far below
/// any physical difference (the budget terms are mJ).
constexpr double kEnergyTie = 1e-9;  // J

const char* const kTerms[] = {"E_cum",   "W_wing",     "W_leg",  "E_collision",
                              "W_start", "W_rotation", "W_stop", "margin"};

double TermOf(const ResultRow& r, const std::string& t) {
  if (t == "E_cum") return r.E_cum_J;
  if (t == "W_wing") return r.W_wing_J;
  if (t == "W_leg") return r.W_leg_J;
  if (t == "E_collision") return r.E_collision_J;
  if (t == "W_start") return r.W_start_J;
  if (t == "W_rotation") return r.W_rotation_J;
  if (t == "W_stop") return r.W_stop_J;
  return r.margin_J;
}

std::string Where(const std::string& setting) { return setting.empty() ? "-" : setting; }

}  // namespace

std::vector<PhaseRanking> RankPhases(const std::vector<ResultRow>& rows) {
  std::map<Group, std::map<double, PhaseScore>> acc;
  for (const auto& r : rows) {
    if (!Valid(r)) continue;
    PhaseScore& s = acc[{r.setting, r.engine, r.attempt}][r.phase];
    s.phase = r.phase;
    ++s.cells;
    s.successes += r.outcome == "success";
    s.mean_margin_J += r.margin_J;
  }
  std::vector<PhaseRanking> out;
  for (auto& [g, byphase] : acc) {
    PhaseRanking pr{std::get<0>(g), std::get<1>(g), std::get<2>(g), {}, 0, 0};
    for (auto& [p, s] : byphase) {
      s.mean_margin_J /= static_cast<double>(std::max<std::size_t>(s.cells, 1));
      pr.phases.push_back(s);
    }
    // Fractions, not counts, so a phase with a failed cell is not penalised twice. Mirror-image
    // phases tie to round-off: a tie within kEnergyTie goes to the later phase (phases ascend).
    const auto frac = [](const PhaseScore& s) {
      return static_cast<double>(s.successes) / static_cast<double>(s.cells);
    };
    const PhaseScore* good = &pr.phases.front();
    const PhaseScore* bad = &pr.phases.front();
    for (const PhaseScore& s : pr.phases) {
      const bool good_tie =
          frac(s) == frac(*good) && std::abs(s.mean_margin_J - good->mean_margin_J) <= kEnergyTie;
      if (frac(s) > frac(*good) ||
          (frac(s) == frac(*good) && s.mean_margin_J > good->mean_margin_J + kEnergyTie) ||
          good_tie)
        good = &s;
      const bool bad_tie =
          frac(s) == frac(*bad) && std::abs(s.mean_margin_J - bad->mean_margin_J) <= kEnergyTie;
      if (frac(s) < frac(*bad) ||
          (frac(s) == frac(*bad) && s.mean_margin_J < bad->mean_margin_J - kEnergyTie) || bad_tie)
        bad = &s;
    }
    pr.good = good->phase;
    pr.bad = bad->phase;
    out.push_back(std::move(pr));
  }
  return out;
}

std::vector<TermContrast> ContrastPhases(const std::vector<ResultRow>& rows,
                                         const PhaseRanking& pr) {
  std::map<std::pair<double, double>, const ResultRow*> good, bad;
  for (const auto& r : rows) {
    if (r.setting != pr.setting || r.engine != pr.engine || r.attempt != pr.attempt) continue;
    if (r.phase == pr.good) good[{r.wing_deg, r.leg_deg}] = &r;
    if (r.phase == pr.bad) bad[{r.wing_deg, r.leg_deg}] = &r;
  }
  std::vector<TermContrast> out;
  for (const char* t : kTerms) {
    TermContrast c;
    c.term = t;
    for (const auto& [cell, gr] : good) {
      const auto it = bad.find(cell);
      if (it == bad.end()) continue;
      const double a = TermOf(*gr, t), b = TermOf(*it->second, t);
      if (std::isnan(a) || std::isnan(b)) continue;
      ++c.cells;
      c.good_greater += a > b + kEnergyTie;
      c.mean_good_J += a;
      c.mean_bad_J += b;
      c.mean_abs_difference_J += std::abs(a - b);
    }
    if (c.cells > 0) {
      const double n = static_cast<double>(c.cells);
      c.mean_good_J /= n, c.mean_bad_J /= n, c.mean_abs_difference_J /= n;
    }
    out.push_back(c);
  }
  return out;
}

std::vector<Monotonicity> CheckMonotonicity(const std::vector<ResultRow>& rows) {
  std::set<std::pair<std::string, std::string>> present;
  for (const auto& r : rows) {
    present.insert({r.engine, r.attempt});
    // The Eq. 22 budget's own verdict (E_cum > E_barrier) from the whole-attempt rows.
    if (r.attempt == model::kWholeAttempt) present.insert({r.engine, model::kPredictionAttempt});
  }
  std::vector<Monotonicity> out;
  for (const auto& [engine, attempt] : present) {
    for (const auto& [where, m] : MapsOf(rows, engine, attempt)) {
      Monotonicity mo{where.first, engine, attempt, where.second, 0, 0, 0, 0};
      for (std::size_t l = 0; l < m.leg_deg.size(); ++l) {
        for (std::size_t w = 0; w < m.wing_deg.size(); ++w) {
          const int o = m.outcome[l][w];
          if (o < 0) continue;
          ++mo.cells;
          mo.successes += o == 1;
          if (o == 1 && w + 1 < m.wing_deg.size() && m.outcome[l][w + 1] == 0) ++mo.wing_violations;
          if (o == 1 && l + 1 < m.leg_deg.size() && m.outcome[l + 1][w] == 0) ++mo.leg_violations;
        }
      }
      out.push_back(mo);
    }
  }
  return out;
}

namespace {

/// Good and bad phases, found from the rows (never assumed): the report's table and the JSON.
nlohmann::json PhaseRankingSection(const std::vector<PhaseRanking>& rankings,
                                   std::ostringstream& md) {
  nlohmann::json jr = nlohmann::json::array();
  bool any_ranking = false;
  for (const PhaseRanking& pr : rankings) {
    if (pr.phases.size() < 2) continue;
    if (!any_ranking) {
      md << "### Good and bad phases\n\nGood: the phase with the largest success fraction (ties: "
            "larger mean E_cum - "
            "E_barrier); bad: the smallest; mean margins within 1e-9 J tie, and a tie goes to the "
            "later phase "
            "(mirror-image phases, p and p + 0.5, tie).\n\n| setting | engine | attempt | phases | "
            "good phase | successes | bad phase | "
            "successes |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
      any_ranking = true;
    }
    nlohmann::json ph = nlohmann::json::array();
    const PhaseScore *g = nullptr, *b = nullptr;
    for (const PhaseScore& s : pr.phases) {
      ph.push_back({{"phase", s.phase},
                    {"successes", s.successes},
                    {"cells", s.cells},
                    {"mean_margin_J", s.mean_margin_J}});
      if (s.phase == pr.good) g = &s;
      if (s.phase == pr.bad) b = &s;
    }
    jr.push_back({{"setting", pr.setting},
                  {"engine", pr.engine},
                  {"attempt", pr.attempt},
                  {"good_phase", pr.good},
                  {"bad_phase", pr.bad},
                  {"phases", ph}});
    md << "| " << Where(pr.setting) << " | " << pr.engine << " | " << pr.attempt << " | "
       << pr.phases.size() << " | " << G(pr.good) << " | " << g->successes << "/" << g->cells
       << " | " << G(pr.bad) << " | " << b->successes << "/" << b->cells << " |\n";
  }
  if (any_ranking) md << "\n";
  return jr;
}

/// How nearly W_start and W_stop cancel, at each of the two phases.
nlohmann::json StartStopCancellation(const std::vector<ResultRow>& rows, const PhaseRanking& pr,
                                     std::ostringstream& md) {
  nlohmann::json cancel = nlohmann::json::object();
  for (const double phase : {pr.good, pr.bad}) {
    double net = 0, gross = 0;
    for (const auto& r : rows) {
      if (r.setting != pr.setting || r.engine != pr.engine || r.attempt != pr.attempt ||
          r.phase != phase)
        continue;
      if (std::isnan(r.W_start_J) || std::isnan(r.W_stop_J)) continue;
      net += std::abs(r.W_start_J + r.W_stop_J);
      gross += std::abs(r.W_start_J) + std::abs(r.W_stop_J);
    }
    const double ratio = gross > 0 ? net / gross : kNaN;
    cancel[phase == pr.good ? "good" : "bad"] =
        std::isnan(ratio) ? nlohmann::json(nullptr) : nlohmann::json(ratio);
    md << (phase == pr.good ? "\nsum |W_start + W_stop| / sum (|W_start| + |W_stop|): good phase "
                            : ", bad phase ")
       << (std::isnan(ratio) ? std::string("n/a") : G(std::round(ratio * 1000) / 1000));
  }
  md << " (0: they cancel exactly).\n\n";
  return cancel;
}

/// Each budget term at the good phase against the bad phase, cell by cell. Attempts of one
/// engine whose tables are equal number for number (the budget is measured over the first leg
/// stroke, which the whole attempt and the single stroke share) are printed once, naming both.
nlohmann::json PhaseContrastSection(const std::vector<ResultRow>& rows,
                                    const std::vector<PhaseRanking>& rankings,
                                    std::ostringstream& md) {
  nlohmann::json jc = nlohmann::json::array();
  struct Table {
    const PhaseRanking* pr;
    std::string body;
    std::vector<std::string> attempts;
  };
  std::vector<Table> tables;
  for (const PhaseRanking& pr : rankings) {
    if (pr.phases.size() < 2 || pr.good == pr.bad) continue;
    const std::vector<TermContrast> cs = ContrastPhases(rows, pr);
    nlohmann::json terms = nlohmann::json::array();
    std::ostringstream body;
    body << "| term | cells | good > bad (by > 1e-9 J) | mean at good (mJ) | mean at bad "
         << "(mJ) | mean abs difference (mJ) |\n| --- | --- | --- | --- | --- | --- |\n";
    for (const TermContrast& c : cs) {
      terms.push_back({{"term", c.term},
                       {"cells", c.cells},
                       {"good_greater", c.good_greater},
                       {"mean_good_J", c.mean_good_J},
                       {"mean_bad_J", c.mean_bad_J},
                       {"mean_abs_difference_J", c.mean_abs_difference_J}});
      body << "| " << c.term << " | " << c.cells << " | " << c.good_greater << " | "
           << Mj(c.mean_good_J) << " | " << Mj(c.mean_bad_J) << " | " << Mj(c.mean_abs_difference_J)
           << " |\n";
    }
    // W_start and W_stop: how nearly they cancel, at each of the two phases.
    const nlohmann::json cancel = StartStopCancellation(rows, pr, body);
    jc.push_back({{"setting", pr.setting},
                  {"engine", pr.engine},
                  {"attempt", pr.attempt},
                  {"good_phase", pr.good},
                  {"bad_phase", pr.bad},
                  {"terms", terms},
                  {"start_stop_cancellation", cancel}});
    const auto same = std::find_if(tables.begin(), tables.end(), [&](const Table& t) {
      return t.pr->setting == pr.setting && t.pr->engine == pr.engine && t.pr->good == pr.good &&
             t.pr->bad == pr.bad && t.body == body.str();
    });
    if (same != tables.end())
      same->attempts.push_back(pr.attempt);
    else
      tables.push_back({&pr, body.str(), {pr.attempt}});
  }
  for (const Table& t : tables) {
    std::string attempts;
    for (std::size_t i = 0; i < t.attempts.size(); ++i)
      attempts += (i == 0 ? "" : i + 1 == t.attempts.size() ? " and " : ", ") + t.attempts[i];
    md << "### Good phase " << G(t.pr->good) << " vs bad phase " << G(t.pr->bad) << " ("
       << t.pr->engine << ", " << attempts << (t.pr->setting.empty() ? "" : ", " + t.pr->setting)
       << ")\n\n";
    if (t.attempts.size() > 1) {
      md << "The " << attempts
         << " tables are equal number for number, so they are printed once: the budget is "
            "measured over the first leg stroke after wing stop, which these attempts share.\n\n";
    }
    md << t.body;
  }
  return jc;
}

/// Success against both amplitudes, per map.
nlohmann::json MonotonicitySection(const std::vector<ResultRow>& rows, std::ostringstream& md) {
  const std::vector<Monotonicity> mono = CheckMonotonicity(rows);
  nlohmann::json jm = nlohmann::json::array();
  md << "### Success against both amplitudes\n\nSuccesses per map (attempt `prediction`: the Eq. "
        "22 budget's verdict, "
        "E_cum > E_barrier). A violation: a success with a failure one grid step further along the "
        "axis (more wing amplitude, or more leg amplitude).\n\n| setting | engine | attempt | "
        "phase | successes | wing violations "
        "| leg violations |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Monotonicity& m : mono) {
    jm.push_back({{"setting", m.setting},
                  {"engine", m.engine},
                  {"attempt", m.attempt},
                  {"phase", m.phase},
                  {"successes", m.successes},
                  {"cells", m.cells},
                  {"wing_violations", m.wing_violations},
                  {"leg_violations", m.leg_violations}});
    if (mono.size() <= 64) {
      md << "| " << Where(m.setting) << " | " << m.engine << " | " << m.attempt << " | "
         << G(m.phase) << " | " << m.successes << "/" << m.cells << " | " << m.wing_violations
         << " | " << m.leg_violations << " |\n";
    }
  }
  if (mono.size() > 64)
    md << "| (" << mono.size()
       << " maps: see agreement.json, analyses.monotonicity) | | | | | | |\n";
  md << "\n";
  return jm;
}

/// A heatmap of each budget term of the whole attempt per engine, setting and phase.
void EnergyFigures(const std::vector<ResultRow>& rows, std::ostringstream& md, PaperAnalyses& out) {
  std::set<double> wings, legs;
  std::set<std::string> settings;
  for (const auto& r : rows)
    wings.insert(r.wing_deg), legs.insert(r.leg_deg), settings.insert(r.setting);
  const std::vector<double> wv(wings.begin(), wings.end()), lv(legs.begin(), legs.end());
  std::map<std::string, std::size_t> sidx;
  for (const auto& s : settings) sidx.emplace(s, sidx.size());
  std::map<std::tuple<std::string, std::string, double, std::string>,
           std::vector<std::vector<double>>>
      fields;
  for (const auto& r : rows) {
    if (r.attempt != model::kWholeAttempt) continue;
    for (const char* t : kTerms) {
      auto& f = fields[{r.engine, r.setting, r.phase, t}];
      if (f.empty()) f.assign(lv.size(), std::vector<double>(wv.size(), kNaN));
      const auto l =
          static_cast<std::size_t>(std::lower_bound(lv.begin(), lv.end(), r.leg_deg) - lv.begin());
      const auto w =
          static_cast<std::size_t>(std::lower_bound(wv.begin(), wv.end(), r.wing_deg) - wv.begin());
      f[l][w] = TermOf(r, t);
    }
  }
  md << "### Budget terms (whole attempt)\n\n";
  for (const auto& [k, f] : fields) {
    const auto& [engine, setting, phase, term] = k;
    const std::string tag =
        (settings.size() > 1 ? "s" + std::to_string(sidx[setting]) + "_" : std::string()) +
        "phase_" + G(phase);
    const std::string path = "figures/energy/" + engine + "_" + tag + "_" + term + ".svg";
    const std::string title =
        engine + " " + term + ", phase " + G(phase) + (setting.empty() ? "" : ", " + setting);
    out.figures.push_back(
        {path, HeatmapSvg(title, "wing opening amplitude (deg)", wv,
                          "leg oscillation amplitude (deg)", lv, f, "mJ", 1e3, true)});
    md << "- [" << title << "](" << path << ")\n";
  }
  md << "\n";
}

}  // namespace

PaperAnalyses AnalyseRows(const std::vector<ResultRow>& rows, bool energy_figures) {
  PaperAnalyses out;
  std::ostringstream md;
  md << "## Paper analyses\n\n";
  const std::vector<PhaseRanking> rankings = RankPhases(rows);
  const nlohmann::json jr = PhaseRankingSection(rankings, md);
  const nlohmann::json jc = PhaseContrastSection(rows, rankings, md);
  const nlohmann::json jm = MonotonicitySection(rows, md);
  out.json = {{"phase_rankings", jr}, {"phase_contrasts", jc}, {"monotonicity", jm}};
  if (energy_figures) EnergyFigures(rows, md, out);
  out.markdown = md.str();
  return out;
}

}  // namespace selfright::compare
