// Repeated attempts as probabilities: ensembles, the independence prediction, engines compared,
// and measured trials against them.
#include "probabilities.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "model/engines.h"
#include "model/number_format.h"
#include "model/repeated.h"
#include "model/trial_result.h"
#include "model/vocabulary.h"

namespace selfright::compare {

namespace {

using model::FormatDouble;

bool Valid(const std::string& outcome) {
  const auto o = model::FindName(model::kOutcomeNames, outcome);
  return o && model::IsValidOutcome(*o);
}
bool Righted(const std::string& outcome) {
  const auto o = model::FindName(model::kOutcomeNames, outcome);
  return o && model::IsRighted(*o);
}

/// Circular distance of two phases.
double PhaseDistance(double a, double b) {
  const double d = std::abs(a - b);
  return std::min(d, 1.0 - d);
}

using GroupKey = std::tuple<std::string, std::string, std::string, std::size_t>;
using MapKey5 = std::tuple<std::string, std::string, std::string, double, double>;

/// p(phi) of one engine's single-attempt map at one (wing, leg): 1 righted, 0 not, by phase.
using PhaseMap = std::vector<std::pair<double, double>>;

double Lookup(const PhaseMap& m, double phase) {
  double best = 2, p = kNaN;
  for (const auto& [ph, v] : m) {
    if (PhaseDistance(ph, phase) < best) {
      best = PhaseDistance(ph, phase);
      p = v;
    }
  }
  return p;
}

constexpr double kSameDeg = 1e-6;  // deg: results.csv echoes 12 significant digits

}  // namespace

std::vector<CellProbability> Probabilities(const std::vector<ResultRow>& rows) {
  std::size_t attempts = 0;
  for (const ResultRow& r : rows) {
    if (r.attempt == model::kRepeatedAttempt)
      attempts = std::max(attempts, AttemptPhases(r).size());
  }
  if (attempts == 0) return {};
  std::map<MapKey5, PhaseMap> maps;
  for (const ResultRow& r : rows) {
    if (r.attempt != model::kWholeAttempt || !Valid(r.outcome)) continue;
    maps[{r.engine, r.variant, r.setting, r.wing_deg, r.leg_deg}].push_back(
        {r.phase, Righted(r.outcome) ? 1.0 : 0.0});
  }
  std::map<GroupKey, CellProbability> groups;
  std::map<GroupKey, std::vector<std::vector<double>>> phases;  // valid replicates' drawn phases
  for (const ResultRow& r : rows) {
    if (r.attempt != model::kRepeatedAttempt) continue;
    const GroupKey key{r.engine, r.variant, r.setting, r.cell};
    CellProbability& c = groups[key];
    if (c.righted_by.empty()) {
      c.engine = r.engine;
      c.variant = r.variant;
      c.setting = r.setting;
      c.cell = r.cell;
      c.wing_deg = r.wing_deg;
      c.leg_deg = r.leg_deg;
      c.phase = r.phase;
      c.righted_by.assign(attempts, 0);
    }
    if (!Valid(r.outcome)) {
      ++c.not_valid;
      continue;
    }
    ++c.trials;
    for (std::size_t k = 1; k <= attempts; ++k) {
      if (r.success_attempt > 0 && static_cast<std::size_t>(r.success_attempt) <= k)
        ++c.righted_by[k - 1];
    }
    phases[key].push_back(AttemptPhases(r));
  }
  std::vector<CellProbability> out;
  for (auto& [key, c] : groups) {
    const auto m = maps.find({c.engine, c.variant, c.setting, c.wing_deg, c.leg_deg});
    if (m != maps.end() && m->second.size() >= kPhaseMapMin && c.trials > 0) {
      c.independent.assign(attempts, 0.0);
      for (const std::vector<double>& ph : phases[key]) {
        double survive = 1;
        for (std::size_t k = 1; k <= attempts; ++k) {
          if (k <= ph.size()) survive *= 1.0 - Lookup(m->second, ph[k - 1]);
          c.independent[k - 1] += (1.0 - survive) / static_cast<double>(c.trials);
        }
      }
    }
    out.push_back(c);
  }
  return out;
}

std::size_t AttemptsOf(const std::vector<CellProbability>& p) {
  return p.empty() ? 0 : p.front().righted_by.size();
}

std::string ProbabilitiesCsv(const std::vector<CellProbability>& p) {
  std::ostringstream os;
  os << "engine,variant,setting,cell_index,wing_amplitude_deg,leg_amplitude_deg,phase,attempt_k,"
        "trials,not_valid,righted,P_righted,P_lo,P_hi,P_independent\n";
  for (const CellProbability& c : p) {
    for (std::size_t k = 1; k <= c.righted_by.size(); ++k) {
      const model::Interval w = model::Wilson95(c.righted_by[k - 1], c.trials);
      os << c.engine << "," << CsvName(c.variant) << "," << CsvQuote(CsvName(c.setting)) << ","
         << c.cell << "," << FormatDouble(c.wing_deg) << "," << FormatDouble(c.leg_deg) << ","
         << FormatDouble(c.phase) << "," << k << "," << c.trials << "," << c.not_valid << ","
         << c.righted_by[k - 1] << "," << (c.trials > 0 ? FormatDouble(c.P(k)) : "") << ","
         << (c.trials > 0 ? FormatDouble(w.lo) : "") << ","
         << (c.trials > 0 ? FormatDouble(w.hi) : "") << ","
         << (c.independent.empty() ? "" : FormatDouble(c.independent[k - 1])) << "\n";
    }
  }
  return os.str();
}

namespace {

const CellProbability* Find(const std::vector<CellProbability>& p, const std::string& engine,
                            const std::string& variant, const std::string& setting,
                            std::size_t cell) {
  for (const CellProbability& c : p) {
    if (c.engine == engine && c.variant == variant && c.setting == setting && c.cell == cell)
      return &c;
  }
  return nullptr;
}

/// The engines of the ensembles, in the engine list's order (the template first).
std::vector<std::string> EnginesOf(const std::vector<CellProbability>& p) {
  std::vector<std::string> out;
  for (const model::EngineInfo& e : model::kEngines) {
    if (std::any_of(p.begin(), p.end(),
                    [&](const CellProbability& c) { return c.engine == e.name; }))
      out.push_back(e.name);
  }
  return out;
}

bool Overlap(const CellProbability& a, const CellProbability& b, std::size_t k) {
  if (a.trials == 0 || b.trials == 0) return false;
  const model::Interval x = model::Wilson95(a.righted_by[k - 1], a.trials);
  const model::Interval y = model::Wilson95(b.righted_by[k - 1], b.trials);
  return x.lo <= y.hi && y.lo <= x.hi;
}

/// Where P(N) crosses 0.5 along wing amplitude in one (leg, phase) row, linearly between cells;
/// NaN when it does not.
double Contour(std::vector<std::pair<double, double>> row) {
  std::sort(row.begin(), row.end());
  for (std::size_t i = 0; i + 1 < row.size(); ++i) {
    const double a = row[i].second - 0.5, b = row[i + 1].second - 0.5;
    if ((a < 0) != (b < 0)) return row[i].first + (row[i + 1].first - row[i].first) * a / (a - b);
  }
  return kNaN;
}

}  // namespace

bool ProbabilityCertain(const std::vector<CellProbability>& p, const std::string& setting,
                        std::size_t cell) {
  const std::size_t n = AttemptsOf(p);
  std::vector<const CellProbability*> anchors;
  for (const model::EngineInfo& e : model::kEngines) {
    if (!model::IsAnchor(e.engine)) continue;
    const CellProbability* c = Find(p, e.name, "", setting, cell);
    if (!c) return false;
    anchors.push_back(c);
  }
  for (std::size_t i = 0; i + 1 < anchors.size(); ++i) {
    if (!Overlap(*anchors[i], *anchors[i + 1], n)) return false;
  }
  for (const CellProbability& c : p) {
    if (c.variant.empty() || c.setting != setting || c.cell != cell) continue;
    const CellProbability* base = Find(p, c.engine, "", setting, cell);
    if (!base || !Overlap(*base, c, n)) return false;
  }
  return true;
}

std::vector<ProbabilityComparison> CompareProbabilities(const std::vector<CellProbability>& p) {
  const std::size_t n = AttemptsOf(p);
  std::set<std::string> settings;
  for (const CellProbability& c : p) {
    if (c.variant.empty()) settings.insert(c.setting);
  }
  const std::vector<std::string> engines = EnginesOf(p);
  std::vector<ProbabilityComparison> out;
  for (const std::string& s : settings) {
    for (std::size_t i = 0; i < engines.size(); ++i) {
      for (std::size_t j = i + 1; j < engines.size(); ++j) {
        ProbabilityComparison cmp;
        cmp.a = engines[i];
        cmp.b = engines[j];
        cmp.setting = s;
        double sum = 0, sq = 0, mx = 0;
        std::map<std::pair<double, double>, std::pair<std::vector<std::pair<double, double>>,
                                                      std::vector<std::pair<double, double>>>>
            rows;  // (leg, phase) -> each engine's (wing, P)
        for (const CellProbability& a : p) {
          if (a.engine != cmp.a || !a.variant.empty() || a.setting != s || a.trials == 0) continue;
          const CellProbability* b = Find(p, cmp.b, "", s, a.cell);
          if (!b || b->trials == 0) continue;
          const double d = a.P(n) - b->P(n);
          ++cmp.cells;
          sum += std::abs(d);
          sq += d * d;
          mx = std::max(mx, std::abs(d));
          const bool certain = ProbabilityCertain(p, s, a.cell);
          cmp.certain += certain;
          cmp.per_cell.push_back({a.cell, a.wing_deg, a.leg_deg, a.phase, -d, certain});
          rows[{a.leg_deg, a.phase}].first.push_back({a.wing_deg, a.P(n)});
          rows[{a.leg_deg, a.phase}].second.push_back({b->wing_deg, b->P(n)});
        }
        if (cmp.cells > 0) {
          cmp.mean_abs_dP = sum / static_cast<double>(cmp.cells);
          cmp.brier = sq / static_cast<double>(cmp.cells);
          cmp.max_abs_dP = mx;
        }
        double off = 0;
        for (const auto& [where, two] : rows) {
          const double x = Contour(two.first), y = Contour(two.second);
          if (std::isnan(x) || std::isnan(y)) continue;
          off += std::abs(x - y);
          ++cmp.contour_rows;
        }
        if (cmp.contour_rows > 0)
          cmp.mean_abs_contour_offset_deg = off / static_cast<double>(cmp.contour_rows);
        out.push_back(cmp);
      }
    }
  }
  return out;
}

namespace {

/// The engine's ensemble at a measured cell: its default-variant groups of the run's first
/// setting at that (wing, leg), at the measured phase or, when the measurement has none, pooled
/// over the run's starting phases (an uncontrolled start phase, uniform over the grid's).
CellProbability Pooled(const std::vector<CellProbability>& p, const std::string& engine,
                       const std::string& setting, const MeasuredCell& m) {
  CellProbability out;
  out.engine = engine;
  out.righted_by.assign(AttemptsOf(p), 0);
  for (const CellProbability& c : p) {
    if (c.engine != engine || !c.variant.empty() || c.setting != setting) continue;
    if (std::abs(c.wing_deg - m.wing_deg) > kSameDeg || std::abs(c.leg_deg - m.leg_deg) > kSameDeg)
      continue;
    if (m.phase >= 0 && PhaseDistance(c.phase, m.phase) > kSameDeg) continue;
    out.trials += c.trials;
    for (std::size_t k = 0; k < out.righted_by.size(); ++k) out.righted_by[k] += c.righted_by[k];
  }
  return out;
}

std::string CellName(const MeasuredCell& m) {
  return "wing " + FormatDouble(m.wing_deg) + " deg, leg " + FormatDouble(m.leg_deg) + " deg" +
         (m.phase >= 0 ? ", phase " + FormatDouble(m.phase) : "");
}

struct MeasuredTrial {
  long attempts = 0, righted_at = 0;
};

/// One engine scored on one measured cell's trials: Brier, log-likelihood, outside the interval.
void ScoreCell(EngineVsMeasured& ev, const CellProbability& c, const MeasuredCell& m,
               const std::map<std::string, MeasuredTrial>& trials, std::size_t n) {
  ++ev.cells;
  if (std::isnan(ev.brier)) ev.brier = ev.log_likelihood = 0;
  // Hazards, floored at half a replicate: an ensemble of R cannot tell a probability below
  // about 1 / (R + 1), and a measured event it never saw must not score minus infinity.
  const double floor = 0.5 / (static_cast<double>(c.trials) + 1.0);
  const auto hazard = [&](std::size_t k) {
    const long before = k > 1 ? c.righted_by[k - 2] : 0;
    const long left = c.trials - before;
    const double h =
        left > 0 ? static_cast<double>(c.righted_by[k - 1] - before) / static_cast<double>(left)
                 : 0.0;
    return std::clamp(h, floor, 1.0 - floor);
  };
  for (const auto& [label, t] : trials) {
    const std::size_t upto = std::min<std::size_t>(static_cast<std::size_t>(t.attempts), n);
    const bool y = t.righted_at > 0 && static_cast<std::size_t>(t.righted_at) <= upto;
    const double d = c.P(upto) - (y ? 1.0 : 0.0);
    ev.brier += d * d;
    ++ev.trials;
    for (std::size_t k = 1; k <= upto; ++k) {
      const bool success_here = static_cast<std::size_t>(t.righted_at) == k;
      ev.log_likelihood += std::log(success_here ? hazard(k) : 1.0 - hazard(k));
      if (success_here) break;
    }
  }
  const model::Interval w = model::Wilson95(m.righted_by[n - 1], m.reached[n - 1]);
  if (c.P(n) < w.lo || c.P(n) > w.hi)
    ev.outside.push_back(CellName(m) + ": P " + FormatDouble(c.P(n)) + " outside [" +
                         FormatDouble(w.lo) + ", " + FormatDouble(w.hi) + "]");
}

}  // namespace

MeasuredComparison CompareMeasured(const std::vector<CellProbability>& p,
                                   const std::vector<experiment::MeasuredAttempt>& measured) {
  MeasuredComparison out;
  out.attempts = AttemptsOf(p);
  const std::size_t n = out.attempts;
  if (n == 0 || measured.empty()) return out;
  // Trials per cell, in the file's order of first appearance.
  std::vector<std::tuple<double, double, double>> order;
  std::map<std::tuple<double, double, double>, std::map<std::string, MeasuredTrial>> trials;
  for (const experiment::MeasuredAttempt& a : measured) {
    const auto key = std::make_tuple(a.wing_amplitude_deg, a.leg_amplitude_deg, a.phase);
    if (!trials.count(key)) order.push_back(key);
    MeasuredTrial& t = trials[key][a.trial];
    t.attempts = std::max(t.attempts, a.attempt);
    if (a.righted) t.righted_at = a.attempt;
  }
  std::string setting;
  {
    std::set<std::string> settings;
    for (const CellProbability& c : p) settings.insert(c.setting);
    if (!settings.empty()) setting = *settings.begin();
  }
  for (const std::string& e : EnginesOf(p))
    out.engines.push_back(EngineVsMeasured{e, 0, 0, 0, 0, {}});
  for (const auto& key : order) {
    MeasuredCell m;
    std::tie(m.wing_deg, m.leg_deg, m.phase) = key;
    m.righted_by.assign(n, 0);
    m.reached.assign(n, 0);
    for (const auto& [label, t] : trials[key]) {
      ++m.trials;
      for (std::size_t k = 1; k <= n; ++k) {
        const bool by = t.righted_at > 0 && static_cast<std::size_t>(t.righted_at) <= k;
        m.righted_by[k - 1] += by;
        m.reached[k - 1] += by || static_cast<std::size_t>(t.attempts) >= k;
      }
    }
    out.cells.push_back(m);
    bool any = false;
    for (EngineVsMeasured& ev : out.engines) {
      const CellProbability c = Pooled(p, ev.engine, setting, m);
      if (c.trials == 0) continue;
      any = true;
      ScoreCell(ev, c, m, trials[key], n);
    }
    if (!any) out.not_run.push_back(CellName(m));
  }
  for (EngineVsMeasured& ev : out.engines) {
    if (ev.trials > 0) ev.brier /= static_cast<double>(ev.trials);
  }
  return out;
}

std::string MeasuredCsv(const MeasuredComparison& m, const std::vector<CellProbability>& p) {
  std::ostringstream os;
  os << "source,wing_amplitude_deg,leg_amplitude_deg,phase,attempt_k,trials,righted,P_righted,"
        "P_lo,P_hi\n";
  std::string setting;
  {
    std::set<std::string> settings;
    for (const CellProbability& c : p) settings.insert(c.setting);
    if (!settings.empty()) setting = *settings.begin();
  }
  const auto line = [&](const std::string& source, const MeasuredCell& c, std::size_t k, long n,
                        long righted) {
    const model::Interval w = model::Wilson95(righted, n);
    os << source << "," << FormatDouble(c.wing_deg) << "," << FormatDouble(c.leg_deg) << ","
       << (c.phase >= 0 ? FormatDouble(c.phase) : "") << "," << k << "," << n << "," << righted
       << "," << (n > 0 ? FormatDouble(static_cast<double>(righted) / static_cast<double>(n)) : "")
       << "," << (n > 0 ? FormatDouble(w.lo) : "") << "," << (n > 0 ? FormatDouble(w.hi) : "")
       << "\n";
  };
  for (const MeasuredCell& c : m.cells) {
    for (std::size_t k = 1; k <= m.attempts; ++k) {
      line("measured", c, k, c.reached[k - 1], c.righted_by[k - 1]);
      for (const EngineVsMeasured& e : m.engines) {
        const CellProbability q = Pooled(p, e.engine, setting, c);
        if (q.trials > 0) line(e.engine, c, k, q.trials, q.righted_by[k - 1]);
      }
    }
  }
  return os.str();
}

}  // namespace selfright::compare
