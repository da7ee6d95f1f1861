// Where the template holds: each assumption's sweep, and the anchors' maps measured against
// their own base setting (validity.h).
#include "validity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "compare/format.h"
#include "compare/report.h"
#include "compare/results.h"
#include "compare/svg.h"
#include "experiment/config.h"
#include "experiment/config_schema.h"
#include "model/engines.h"
#include "model/errors.h"
#include "model/grid.h"
#include "sweep.h"

namespace selfright::app {

namespace fs = std::filesystem;

namespace {

using compare::kNaN;

/// One assumption's sweep: the key, its settings in value order (the base first), the anchors it
/// ran and those left out with the rule that refused them.
struct KeyRun {
  std::string key, folder, reason;
  std::vector<std::string> settings, values;
  std::vector<std::string> anchors, dropped;
  int exit_code = 0;
};

/// One anchor map against its base: (value, anchor, attempt, phase).
struct ShiftRow {
  std::string value, anchor, attempt;
  double phase = 0;
  double shift_deg = kNaN;    ///< mean signed shift over the legs where both maps cross
  std::size_t crossings = 0;  ///< legs where both cross
  std::size_t gained = 0, lost = 0;
  double uncertainty_deg = kNaN;       ///< largest shift of the anchor's variants at this setting
  std::size_t certain = 0, agree = 0;  ///< the template against this anchor map, certain cells
};

std::string FolderOf(const std::string& key) {
  std::string f = key;
  std::replace(f.begin(), f.end(), '.', '_');
  return f;
}

/// Loads the effective config of `s` through every rule; "" when it passes, else the first
/// problem.
std::string RefusedBy(const model::ExperimentSpec& s) {
  try {
    model::LoadConfigText(model::FormatEffectiveConfig(s), "<validity>");
    return "";
  } catch (const model::InputError& e) {
    return e.problems().empty() ? std::string(e.what()) : e.problems().front().message;
  }
}

/// The key's sweep with the anchors that can build every one of its values; the others are
/// listed in `run.dropped`. Throws InputError when no anchor can.
model::ExperimentSpec Buildable(const model::ExperimentSpec& sub, KeyRun& run) {
  if (RefusedBy(sub).empty()) {
    for (const model::Engine e : sub.engines)
      if (model::IsAnchor(e)) run.anchors.push_back(model::EngineName(e));
    return sub;
  }
  model::ExperimentSpec kept = sub;
  kept.engines.clear();
  for (const model::Engine e : sub.engines)
    if (!model::IsAnchor(e)) kept.engines.push_back(e);
  const std::vector<model::Engine> others = kept.engines;
  for (const model::Engine e : sub.engines) {
    if (!model::IsAnchor(e)) continue;
    model::ExperimentSpec one = sub;
    one.engines = others;
    one.engines.push_back(e);
    const std::string why = RefusedBy(one);
    if (why.empty()) {
      kept.engines.push_back(e);
      run.anchors.push_back(model::EngineName(e));
    } else {
      run.dropped.push_back(std::string(model::EngineName(e)) + ": " + why);
    }
  }
  const std::string why = RefusedBy(kept);
  if (run.anchors.empty() || !why.empty()) {
    throw model::InputError(
        {model::InputProblem{"<validity>", 0, 0, "grid.sweep." + run.key, "",
                             "no anchor can run this key's values (" +
                                 (why.empty() ? run.dropped.front() : why) + ")"}});
  }
  return kept;
}

/// The template's agreement with `anchor` on the certain cells of the map (setting, phase), from
/// the sweep's agreement.json.
void CertainAgreement(const nlohmann::json& agreement, const std::string& setting, double phase,
                      const std::string& anchor, const std::string& attempt, ShiftRow& row) {
  const std::string pairing = attempt == "whole" ? "whole_attempt" : "single_stroke";
  for (const nlohmann::json& m : agreement.value("maps", nlohmann::json::array())) {
    if (m["setting"] != setting || m["pairing"] != pairing || m["a"]["engine"] != "template" ||
        m["b"]["engine"] != anchor || std::abs(m["phase"].get<double>() - phase) > 1e-12)
      continue;
    row.certain = m["certain"]["cells"].get<std::size_t>();
    row.agree = m["certain"]["agree"].get<std::size_t>();
  }
}

/// The largest boundary shift any numerical variant of `anchor` shows against its default at
/// this setting and phase (NaN when none ran).
double VariantUncertainty(const std::vector<compare::ResultRow>& rows, const std::string& anchor,
                          const std::string& attempt, const compare::MapKey& at,
                          const compare::OutcomeMap& def) {
  std::set<std::string> variants;
  for (const auto& r : rows)
    if (r.engine == anchor && !r.variant.empty()) variants.insert(r.variant);
  double worst = kNaN;
  for (const std::string& v : variants) {
    const auto vm = compare::MapsOf(rows, anchor, attempt, v);
    if (!vm.count(at)) continue;
    for (const auto& s : compare::BoundaryShifts(def, vm.at(at))) {
      if (std::isnan(s.shift_deg)) continue;
      worst = std::isnan(worst) ? std::abs(s.shift_deg) : std::max(worst, std::abs(s.shift_deg));
    }
  }
  return worst;
}

/// Every (value, anchor, attempt, phase) of one key's sweep against its base setting.
std::vector<ShiftRow> ShiftsOf(const KeyRun& run, const std::vector<compare::ResultRow>& rows,
                               const nlohmann::json& agreement) {
  std::vector<ShiftRow> out;
  std::set<double> phases;
  std::set<std::string> attempts;
  for (const auto& r : rows) phases.insert(r.phase), attempts.insert(r.attempt);
  for (const std::string& anchor : run.anchors) {
    for (const char* att : {"whole", "single_stroke"}) {
      if (!attempts.count(att)) continue;
      const auto maps = compare::MapsOf(rows, anchor, att);
      for (const double phase : phases) {
        const compare::MapKey base{run.settings[0], phase};
        if (!maps.count(base)) continue;
        for (std::size_t i = 0; i < run.settings.size(); ++i) {
          const compare::MapKey at{run.settings[i], phase};
          if (!maps.count(at)) continue;
          ShiftRow row{run.values[i], anchor, att, phase};
          double sum = 0;
          for (const auto& s : compare::BoundaryShifts(maps.at(base), maps.at(at))) {
            row.gained += s.gained, row.lost += s.lost;
            if (!std::isnan(s.shift_deg)) sum += s.shift_deg, ++row.crossings;
          }
          if (row.crossings) row.shift_deg = sum / static_cast<double>(row.crossings);
          row.uncertainty_deg = VariantUncertainty(rows, anchor, att, at, maps.at(at));
          CertainAgreement(agreement, run.settings[i], phase, anchor, att, row);
          out.push_back(row);
        }
      }
    }
  }
  return out;
}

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

/// The key's section of the report: what ran, and one row per value, anchor, attempt and phase.
std::string KeySection(const KeyRun& run, const std::vector<ShiftRow>& rows) {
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
    md << "| " << r.value << " | " << r.anchor << " | " << r.attempt << " | " << compare::G(r.phase)
       << " | " << Deg(r.shift_deg) << " | " << r.crossings << " | " << r.gained << " | " << r.lost
       << " | "
       << (std::isnan(r.uncertainty_deg) ? std::string("-") : compare::Fmt(r.uncertainty_deg, 2))
       << " | " << (judged ? (std::abs(r.shift_deg) > r.uncertainty_deg ? "yes" : "no") : "-")
       << " | " << Fraction(r.agree, r.certain) << " |\n";
  }
  md << "\n";
  return md.str();
}

/// x of each value in the figures: the numbers when every value is a finite number, else the
/// values' positions (0 = the base), said in the axis label.
std::vector<double> FigureX(const KeyRun& run, std::string& label) {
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

/// Shift and agreement against the parameter, per anchor and attempt, over the phases.
std::vector<std::pair<std::string, std::string>> KeyFigures(const KeyRun& run,
                                                            const std::vector<ShiftRow>& rows) {
  std::string xlabel;
  const std::vector<double> x = FigureX(run, xlabel);
  std::vector<compare::Curve> shift, agree;
  for (const std::string& anchor : run.anchors) {
    for (const char* att : {"whole", "single_stroke"}) {
      compare::Curve s{
          anchor + " " + att, model::FindEngine(anchor)->colour, std::string(att) != "whole", {}};
      compare::Curve a = s;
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
           compare::CurvesSvg(run.key + ": anchor boundary shift from the base, mean over phases",
                              xlabel, "boundary shift (deg of wing amplitude)", shift, {})},
          {"figures/validity_" + run.folder + "_agreement.svg",
           compare::CurvesSvg(run.key + ": template agreement with the anchor, certain cells",
                              xlabel, "agreement", agree, {}, 0.0, 1.0)}};
}

/// The largest |shift| of a key's rows beyond its base (NaN when no map crossed), and where.
const ShiftRow* LargestShift(const KeyRun& run, const std::vector<ShiftRow>& rows) {
  const ShiftRow* best = nullptr;
  for (const ShiftRow& r : rows) {
    if (r.value == run.values[0] || std::isnan(r.shift_deg)) continue;
    if (!best || std::abs(r.shift_deg) > std::abs(best->shift_deg)) best = &r;
  }
  return best;
}

/// The ranking: each key by the largest boundary shift it causes, with its lowest agreement.
std::string Ranking(const std::vector<KeyRun>& runs,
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
       << (big ? big->value + ", " + big->anchor + ", " + big->attempt + ", " +
                     compare::G(big->phase)
               : std::string("-"))
       << " | "
       << (big && !std::isnan(big->uncertainty_deg) ? compare::Fmt(big->uncertainty_deg, 2) : "-")
       << " | " << (low <= 1 ? compare::Fmt(low) : "-") << " ("
       << (base <= 1 ? compare::Fmt(base) : "-") << ") |\n";
  }
  md << "\n";
  return md.str();
}

nlohmann::json RowsJson(const KeyRun& run, const std::vector<ShiftRow>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const ShiftRow& r : rows) {
    j.push_back({{"value", r.value},
                 {"anchor", r.anchor},
                 {"attempt", r.attempt},
                 {"phase", r.phase},
                 {"shift_deg", compare::JsonNum(r.shift_deg)},
                 {"legs_crossing", r.crossings},
                 {"gained", r.gained},
                 {"lost", r.lost},
                 {"numerical_uncertainty_deg", compare::JsonNum(r.uncertainty_deg)},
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

/// Runs one key's sweep into DIR/FOLDER and reads back what it measured.
KeyRun RunKey(const model::ExperimentSpec& spec, std::size_t i, const fs::path& dir,
              const RunOptions& opt) {
  KeyRun run;
  const model::OneKey one = model::OneAtATime(spec, i);
  const model::GridSpec::Swept& sw = one.sweep;
  run.key = sw.key;
  run.folder = FolderOf(sw.key);
  const auto* k = model::config_detail::FindKey(sw.key);
  run.reason = k ? k->reason : "";
  if (!run.reason.empty()) run.reason[0] = static_cast<char>(std::toupper(run.reason[0]));
  model::ExperimentSpec sub = Buildable(model::ValiditySpec(spec, i), run);
  sub.name = spec.name + "_" + run.folder;
  // The base first, then the others in the sweep's order.
  std::vector<std::size_t> order{one.base};
  for (std::size_t j = 0; j < sw.values.size(); ++j)
    if (j != one.base) order.push_back(j);
  for (const std::size_t j : order) {
    const std::string s = model::CellSetting(sub, j * model::BaseCellCount(sub.grid));
    run.settings.push_back(s);
    run.values.push_back(s.substr(s.find('=') + 1));
  }
  RunOptions o = opt;
  o.out = (dir / run.folder).string();
  run.exit_code = RunJob(sub, o);
  return run;
}

}  // namespace

int Validity(const model::ExperimentSpec& spec, const RunOptions& opt) {
  const std::string started = compare::UtcNow();
  const OutputFolder folder(OutFolder(opt.out, spec, started), OutputFolder::Use::kNew);
  const fs::path& dir = folder.path();
  std::vector<KeyRun> runs;
  std::vector<std::vector<ShiftRow>> shifts;
  nlohmann::json keys = nlohmann::json::array();
  std::ostringstream body;
  std::vector<std::pair<std::string, std::string>> figures;
  int code = 0;
  for (std::size_t i = 0; i < spec.grid.sweep.size(); ++i) {
    runs.push_back(RunKey(spec, i, dir, opt));
    const KeyRun& run = runs.back();
    code = std::max(code, run.exit_code);
    const fs::path sub = dir / run.folder;
    const auto rows = compare::ParseResultsCsvFile((sub / "results.csv").string());
    std::ifstream in(sub / "agreement.json");
    const nlohmann::json agreement = nlohmann::json::parse(in, nullptr, false);
    shifts.push_back(ShiftsOf(run, rows, agreement.is_discarded() ? nlohmann::json{} : agreement));
    body << KeySection(run, shifts.back());
    for (auto& f : KeyFigures(run, shifts.back())) figures.push_back(std::move(f));
    keys.push_back(RowsJson(run, shifts.back()));
  }
  WriteFigures(dir, figures, spec.output);
  std::ostringstream md;
  md << "# Where the template holds: " << spec.name << "\n\n";
  for (const std::string& line : ReportHeader(spec, opt.config_label, opt.overrides))
    md << line << "\n";
  md << "\nEach `[grid.sweep]` key swept alone from the value the config gives it (the base), the "
        "other keys at the config's values. A shift is the anchor map's boundary against its own "
        "map at the base, in degrees of wing amplitude (positive: the setting needs more); it is "
        "beyond the anchor's numerical uncertainty when larger than the largest shift of that "
        "anchor's own numerical variants at the same setting.\n\n"
     << Ranking(runs, shifts) << body.str() << ProvenanceMarkdown(spec);
  compare::WriteFileAtomic((dir / "report.md").string(), md.str());
  compare::WriteFileAtomic((dir / "validity.json").string(),
                           nlohmann::json{{"keys", keys}}.dump(2) + "\n");
  nlohmann::json m = compare::MakeManifest(BuildInfo(), spec, opt.threads, started,
                                           compare::UtcNow(), model::BaseCellCount(spec.grid));
  m["analysis"] = "validity";
  m["files"] = {{"report.md", "the ranking and each key's shift and agreement table"},
                {"validity.json", "the same rows"},
                {"figures/", "validity_KEY_shift.svg, validity_KEY_agreement.svg"},
                {"KEY/", "each key's sweep: a results folder of its own"}};
  compare::WriteFileAtomic((dir / "manifest.json").string(), m.dump(2) + "\n");
  std::printf("validity: %zu assumptions; %s\n", runs.size(), (dir / "report.md").string().c_str());
  return code;
}

}  // namespace selfright::app
