// Which cells the anchors are sure of: every anchor's outcome valid, the anchors agreeing, and each
// keeping its outcome under each of its numerical variants.
#include "certainty.h"

#include <map>
#include <set>
#include <tuple>

#include "model/vocabulary.h"

namespace selfright::compare {

CertaintyMaps Certainty(const std::vector<ResultRow>& rows, const std::string& attempt_in) {
  const std::string attempt =
      attempt_in == model::kPredictionAttempt ? model::kSingleStrokeAttempt : attempt_in;
  std::vector<std::string> anchors;
  for (const std::string& e : EnginesOf(rows)) {
    if (IsAnchorName(e)) anchors.push_back(e);
  }
  std::map<std::string, std::set<std::string>> variants;  // anchor -> variants in the rows
  // A variant's trial with no outcome (invalid, a fault) leaves its anchor unsure of the cell,
  // where a variant that did not run on it says nothing: (anchor, variant, map, wing, leg).
  std::set<std::tuple<std::string, std::string, MapKey, double, double>> variant_without_outcome;
  for (const auto& r : rows) {
    if (!IsAnchorName(r.engine) || r.variant.empty() || r.attempt != attempt) continue;
    variants[r.engine].insert(r.variant);
    if (!CountsAsOutcome(r.outcome)) {
      variant_without_outcome.insert(
          {r.engine, r.variant, MapKey{r.setting, r.phase}, r.wing_deg, r.leg_deg});
    }
  }
  std::map<std::string, std::map<MapKey, OutcomeMap>> base;
  std::map<std::pair<std::string, std::string>, std::map<MapKey, OutcomeMap>> var;
  for (const std::string& a : anchors) {
    base[a] = MapsOf(rows, a, attempt);
    for (const std::string& v : variants[a]) var[{a, v}] = MapsOf(rows, a, attempt, v);
  }
  CertaintyMaps out;
  std::set<MapKey> keys;
  for (const auto& [a, maps] : base) {
    for (const auto& [k, m] : maps) keys.insert(k);
  }
  for (const MapKey& k : keys) {
    const OutcomeMap* any = nullptr;
    for (const std::string& a : anchors) {
      if (base[a].count(k)) any = &base[a].at(k);
    }
    std::vector<std::vector<CellCertainty>> c(any->leg_deg.size(),
                                              std::vector<CellCertainty>(any->wing_deg.size()));
    for (std::size_t l = 0; l < any->leg_deg.size(); ++l) {
      for (std::size_t w = 0; w < any->wing_deg.size(); ++w) {
        std::string why;
        int first = -2;
        for (const std::string& a : anchors) {
          const int o = base[a].count(k) ? base[a].at(k).at(l, w) : -1;
          if (o < 0) {
            why += (why.empty() ? "" : "; ") + a + " has no valid outcome";
            continue;
          }
          if (first == -2)
            first = o;
          else if (o != first && why.find("anchors disagree") == std::string::npos)
            why += (why.empty() ? "" : "; ") + std::string("anchors disagree");
          for (const std::string& v : variants[a]) {
            const auto& vm = var[{a, v}];
            const int ov = vm.count(k) ? vm.at(k).at(l, w) : -1;
            if (ov >= 0 && ov != o) why += (why.empty() ? "" : "; ") + a + " " + v + " differs";
            if (variant_without_outcome.count({a, v, k, any->wing_deg[w], any->leg_deg[l]}))
              why += (why.empty() ? "" : "; ") + a + " " + v + " has no valid outcome";
          }
        }
        c[l][w] = CellCertainty{why.empty() && first != -2,
                                why.empty() && first == -2 ? "no anchor" : why};
      }
    }
    out[k] = c;
  }
  return out;
}

CellCounts CountOn(const OutcomeMap& a, const OutcomeMap& b,
                   const std::vector<std::vector<CellCertainty>>* mask) {
  CellCounts c;
  for (std::size_t l = 0; l < a.leg_deg.size(); ++l) {
    for (std::size_t w = 0; w < a.wing_deg.size(); ++w) {
      if (mask && !(*mask)[l][w].certain) continue;
      const int x = a.at(l, w), y = b.at(l, w);
      if (x < 0 || y < 0) continue;
      ++c.cells;
      if (x && y)
        ++c.both_succeed;
      else if (!x && !y)
        ++c.both_fail;
      else if (x)
        ++c.a_only;
      else
        ++c.b_only;
    }
  }
  return c;
}

}  // namespace selfright::compare
