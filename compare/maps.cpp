// Outcome maps of result rows, the engines in them, and boundary shifts between two maps.
#include "maps.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "format.h"
#include "model/engines.h"
#include "model/trial_result.h"

namespace selfright::compare {

bool CountsAsOutcome(const std::string& o) {
  return o == model::OutcomeName(model::Outcome::kSuccess) ||
         o == model::OutcomeName(model::Outcome::kFailure) ||
         o == model::OutcomeName(model::Outcome::kSuccessWhileClosing);
}

namespace {
const char* const kSuccessName = model::OutcomeName(model::Outcome::kSuccess);
}  // namespace

std::map<MapKey, OutcomeMap> MapsOf(const std::vector<ResultRow>& rows, const std::string& engine,
                                    const std::string& attempt, const std::string& variant) {
  std::set<double> wings, legs;
  for (const auto& r : rows) {
    wings.insert(r.wing_deg);
    legs.insert(r.leg_deg);
  }
  const std::vector<double> wv(wings.begin(), wings.end()), lv(legs.begin(), legs.end());
  std::map<MapKey, OutcomeMap> out;
  const bool prediction = attempt == model::kPredictionAttempt;
  for (const auto& r : rows) {
    if (r.engine != engine || r.variant != variant ||
        r.attempt != (prediction ? model::kWholeAttempt : attempt))
      continue;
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
    const auto l =
        static_cast<std::size_t>(std::lower_bound(lv.begin(), lv.end(), r.leg_deg) - lv.begin());
    const auto w =
        static_cast<std::size_t>(std::lower_bound(wv.begin(), wv.end(), r.wing_deg) - wv.begin());
    m.outcome[l][w] = prediction                   ? (r.predicted == kSuccessName ? 1 : 0)
                      : CountsAsOutcome(r.outcome) ? (r.outcome == kSuccessName ? 1 : 0)
                                                   : -1;
    m.margin[l][w] = r.margin_J;
  }
  return out;
}

bool IsAnchorName(const std::string& engine) { return engine != model::kTemplateName; }

std::vector<std::string> EnginesOf(const std::vector<ResultRow>& rows) {
  std::set<std::string> seen;
  for (const auto& r : rows) seen.insert(r.engine);
  std::vector<std::string> out;
  for (const model::EngineInfo& e : model::kEngines) {
    if (seen.erase(e.name)) out.push_back(e.name);
  }
  out.insert(out.end(), seen.begin(), seen.end());
  return out;
}

std::vector<BoundaryShiftRow> BoundaryShifts(const OutcomeMap& a, const OutcomeMap& b,
                                             bool a_margin, bool b_margin) {
  const auto ba = a_margin ? MarginBoundary(a) : OutcomeBoundary(a);
  const auto bb = b_margin ? MarginBoundary(b) : OutcomeBoundary(b);
  std::vector<BoundaryShiftRow> out;
  for (std::size_t l = 0; l < a.leg_deg.size(); ++l) {
    BoundaryShiftRow r;
    r.leg_deg = a.leg_deg[l];
    r.a = ba[l];
    r.b = bb[l];
    if (r.a.kind == "crossing" && r.b.kind == "crossing") r.shift_deg = r.b.wing_deg - r.a.wing_deg;
    for (std::size_t w = 0; w < a.wing_deg.size() && l < b.leg_deg.size(); ++w) {
      const int x = a.at(l, w), y = b.at(l, w);
      if (x < 0 || y < 0) continue;
      r.gained += (y == 1 && x == 0);
      r.lost += (y == 0 && x == 1);
    }
    out.push_back(r);
  }
  return out;
}

std::string BoundaryShiftTable(const std::vector<BoundaryShiftRow>& rows, const std::string& a_name,
                               const std::string& b_name) {
  std::ostringstream os;
  char line[256];
  const auto where = [](const BoundaryPoint& p) {
    return p.kind == "crossing" ? Fmt(p.wing_deg, 2) : p.kind;
  };
  std::snprintf(line, sizeof line, "  %8s %16s %16s %10s %7s %5s   (A = %s, B = %s)\n", "leg_deg",
                "A_boundary_deg", "B_boundary_deg", "shift_deg", "gained", "lost", a_name.c_str(),
                b_name.c_str());
  os << line;
  for (const auto& r : rows) {
    std::snprintf(
        line, sizeof line, "  %8s %16s %16s %10s %7zu %5zu\n", Fmt(r.leg_deg, 4, true).c_str(),
        where(r.a).c_str(), where(r.b).c_str(),
        std::isnan(r.shift_deg)
            ? "n/a"
            : (r.shift_deg >= 0 ? "+" + Fmt(r.shift_deg, 2) : Fmt(r.shift_deg, 2)).c_str(),
        r.gained, r.lost);
    os << line;
  }
  return os.str();
}

}  // namespace selfright::compare
