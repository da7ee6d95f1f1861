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
#include "compare/validity.h"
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

std::string FolderOf(const std::string& key) {
  std::string f = key;
  std::replace(f.begin(), f.end(), '.', '_');
  return f;
}

/// Loads the effective config of `s` through every rule; "" when it passes, else the first
/// problem.
std::string RefusedBy(const experiment::ExperimentSpec& s) {
  try {
    experiment::LoadConfigText(experiment::FormatEffectiveConfig(s), "<validity>");
    return "";
  } catch (const model::InputError& e) {
    return e.problems().empty() ? std::string(e.what()) : e.problems().front().message;
  }
}

/// The key's sweep with the anchors that can build every one of its values; the others are
/// listed in `run.dropped`. Throws InputError when no anchor can.
experiment::ExperimentSpec Buildable(const experiment::ExperimentSpec& sub,
                                     compare::ValidityKey& run) {
  if (RefusedBy(sub).empty()) {
    for (const model::Engine e : sub.engines)
      if (model::IsAnchor(e)) run.anchors.push_back(model::EngineName(e));
    return sub;
  }
  experiment::ExperimentSpec kept = sub;
  kept.engines.clear();
  for (const model::Engine e : sub.engines)
    if (!model::IsAnchor(e)) kept.engines.push_back(e);
  const std::vector<model::Engine> others = kept.engines;
  for (const model::Engine e : sub.engines) {
    if (!model::IsAnchor(e)) continue;
    experiment::ExperimentSpec one = sub;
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

/// Runs one key's sweep into DIR/FOLDER and reads back what it measured.
compare::ValidityKey RunKey(const experiment::ExperimentSpec& spec, std::size_t i,
                            const fs::path& dir, const RunOptions& opt) {
  compare::ValidityKey run;
  const experiment::OneKey one = experiment::OneAtATime(spec, i);
  const model::GridSpec::Swept& sw = one.sweep;
  run.key = sw.key;
  run.folder = FolderOf(sw.key);
  const auto* k = experiment::config_detail::FindKey(sw.key);
  run.reason = k ? k->reason : "";
  if (!run.reason.empty()) run.reason[0] = static_cast<char>(std::toupper(run.reason[0]));
  experiment::ExperimentSpec sub = Buildable(experiment::ValiditySpec(spec, i), run);
  sub.name = spec.name + "_" + run.folder;
  // The base first, then the others in the sweep's order.
  std::vector<std::size_t> order{one.base};
  for (std::size_t j = 0; j < sw.values.size(); ++j)
    if (j != one.base) order.push_back(j);
  for (const std::size_t j : order) {
    const std::string s = experiment::CellSetting(sub, j * model::BaseCellCount(sub.grid));
    run.settings.push_back(s);
    run.values.push_back(s.substr(s.find('=') + 1));
  }
  RunOptions o = opt;
  o.out = (dir / run.folder).string();
  run.exit_code = RunJob(sub, o);
  return run;
}

}  // namespace

int Validity(const experiment::ExperimentSpec& spec, const RunOptions& opt) {
  const std::string started = compare::UtcNow();
  const OutputFolder folder(OutFolder(opt.out, spec, started), OutputFolder::Use::kNew);
  const fs::path& dir = folder.path();
  std::vector<compare::ValidityKey> runs;
  std::vector<std::vector<compare::ShiftRow>> shifts;
  nlohmann::json keys = nlohmann::json::array();
  std::ostringstream body;
  std::vector<std::pair<std::string, std::string>> figures;
  int code = 0;
  for (std::size_t i = 0; i < spec.grid.sweep.size(); ++i) {
    runs.push_back(RunKey(spec, i, dir, opt));
    const compare::ValidityKey& run = runs.back();
    code = std::max(code, run.exit_code);
    const fs::path sub = dir / run.folder;
    const auto rows = compare::ParseResultsCsvFile((sub / "results.csv").string());
    shifts.push_back(compare::ValidityShifts(run, rows));
    body << compare::ValiditySection(run, shifts.back());
    for (auto& f : compare::ValidityFigures(run, shifts.back())) figures.push_back(std::move(f));
    keys.push_back(compare::ValidityJson(run, shifts.back()));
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
     << compare::ValidityRanking(runs, shifts) << body.str() << ProvenanceMarkdown(spec);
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
