// The stages of a run after its trials: the anchors' refined boundaries, the explanation stage,
// the report and its figures, the thresholds, and manifest.json last.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include "cluster.h"
#include "compare/render.h"
#include "compare/report.h"
#include "compare/report_html.h"
#include "compare/results.h"
#include "engine_registry.h"
#include "experiment/config.h"
#include "explain_stage.h"
#include "model/errors.h"
#include "model/grid.h"
#include "run_job.h"
#include "run_parts.h"
#include "sweep.h"
#include "variants.h"

namespace selfright::app {

namespace fs = std::filesystem;

namespace {

/// Bisection of each anchor's success boundary along wing amplitude at each leg amplitude and
/// phase, for each attempt: starts from the grid's last failure and the next amplitude (which
/// succeeds) and halves the bracket `steps` times with fresh trials of that anchor.
compare::RefinedBoundaries RefineAnchorBoundaries(const experiment::ExperimentSpec& spec,
                                                  const std::vector<compare::ResultRow>& rows,
                                                  int steps, int threads) {
  compare::RefinedBoundaries out;
  for (model::Engine engine : spec.engines) {
    if (!IsAnchor(engine)) continue;
    for (const model::Attempt attempt : spec.attempts) {
      if (attempt == model::Attempt::kRepeated) continue;  // compared by probability, not bisected
      for (const auto& [where, m] :
           compare::MapsOf(rows, model::EngineName(engine), model::Name(attempt))) {
        const double phase = where.second;
        // The experiment at this map's setting: the first cell of the grid that has it.
        experiment::ExperimentSpec at = spec;
        for (const auto& r : rows) {
          if (r.setting == where.first) {
            at = experiment::SpecForCell(spec, r.cell);
            break;
          }
        }
        const std::vector<compare::BoundaryPoint> pts =
            BisectBoundary(m, steps, threads, [&](std::size_t l, std::size_t, double wing_deg) {
              experiment::ExperimentSpec e = at;
              e.control.single_stroke = attempt == model::Attempt::kSingleStroke;
              const model::TrialPoint p{model::DegToRad(wing_deg), model::DegToRad(m.leg_deg[l]),
                                        phase};
              return RunEngineTrial(engine, e, p).outcome == model::Outcome::kSuccess;
            });
        out[{where, std::string(model::EngineName(engine)) + "/" + model::Name(attempt)}] = pts;
      }
    }
  }
  return out;
}

}  // namespace

void WriteFigures(const fs::path& dir,
                  const std::vector<std::pair<std::string, std::string>>& figures,
                  const experiment::OutputSettings& output) {
  const auto wants = [&](const char* f) {
    return std::find(output.figure_formats.begin(), output.figure_formats.end(), f) !=
           output.figure_formats.end();
  };
  for (const auto& [path, svg] : figures) {
    const fs::path p = dir / path;
    fs::create_directories(p.parent_path());
    compare::WriteFileAtomic(p.string(), svg);
    if (wants("png")) compare::RenderPng(svg, fs::path(p).replace_extension(".png").string());
    if (wants("pdf")) compare::RenderPdf(svg, fs::path(p).replace_extension(".pdf").string());
  }
}

std::vector<std::string> ReportHeader(const experiment::ExperimentSpec& spec,
                                      const std::string& config_label,
                                      const std::vector<std::string>& overrides) {
  std::vector<std::string> h;
  h.push_back("Experiment `" + spec.name + "`" +
              (config_label.empty() ? std::string() : ", config " + config_label) + ".");
  for (const std::string& o : overrides) h.push_back("Override: `--set " + o + "`.");
  for (const auto& sw : spec.grid.sweep) {
    std::string vals;
    for (std::size_t i = 0; i < sw.values.size(); ++i) {
      vals += (i ? ", " : "") +
              (sw.choices.empty() ? model::FormatDouble(sw.values[i]) : sw.choices[i]);
    }
    h.push_back("Swept setting: `" + sw.key + "` = " + vals + ".");
  }
  return h;
}

std::string ProvenanceMarkdown(const experiment::ExperimentSpec& spec) {
  const nlohmann::json info = BuildInfo();
  return "## Provenance\n\nconfig_hash `" + experiment::ConfigHash(spec) + "`; selfright " +
         JsonString(info, "version") + " (git " + JsonString(info, "git_commit") +
         "); effective config and library versions in `manifest.json`.\n";
}

namespace {

/// The report's settings line: what each engine ran with (every setting: manifest.json).
std::string SettingsLine(const experiment::ExperimentSpec& spec) {
  std::ostringstream prov;
  prov << "\nSettings: ";
  for (const EngineEntry& e : EngineRegistry()) prov << e.settings_text(spec) << "; ";
  prov << "anchor motor ramp " << model::FormatDouble(spec.anchor.motor_ramp) << " s, wing mass "
       << model::FormatDouble(spec.anchor.wing_mass) << " kg (every setting: manifest.json).\n";
  return prov.str();
}

/// The config's agreement thresholds against the report's maps: 1 when one is missed, each miss
/// a line in `lines`.
int CheckThresholds(const experiment::ExperimentSpec& spec, const nlohmann::json& agreement,
                    std::string* threshold_lines) {
  int rc = 0;
  for (const auto& m : agreement["maps"]) {
    if (JsonString(m, "pairing") != model::Name(spec.thresholds.pairing) ||
        JsonString(m["a"], "engine") != model::kTemplateName)
      continue;
    const nlohmann::json& counts = spec.thresholds.certain_cells_only ? m["certain"] : m;
    const double agr = counts["agreement"].is_null() ? 0.0 : counts["agreement"].get<double>();
    const std::string what = "phase " + model::FormatDouble(m["phase"].get<double>()) + " " +
                             model::Name(spec.thresholds.pairing) + " template vs " +
                             JsonString(m["b"], "engine") +
                             (spec.thresholds.certain_cells_only ? " (certain cells)" : "");
    if (agr < spec.thresholds.min_agreement) {
      rc = 1;
      *threshold_lines += "threshold failed: " + what + " agreement " + model::FormatDouble(agr) +
                          " < " + model::FormatDouble(spec.thresholds.min_agreement) + "\n";
    }
    const auto& off = m["mean_abs_boundary_offset_deg"];
    if (!off.is_null() && off.get<double>() > spec.thresholds.max_mean_abs_offset_deg) {
      rc = 1;
      *threshold_lines += "threshold failed: " + what + " mean |boundary offset| " +
                          model::FormatDouble(off.get<double>()) + " deg > " +
                          model::FormatDouble(spec.thresholds.max_mean_abs_offset_deg) + " deg\n";
    }
  }
  return rc;
}

}  // namespace

/// The comparison stage of a finished run, from its results.csv (read back from the folder, so
/// the table is never held as text): maps, pairings, figures, report, thresholds, then
/// manifest.json last (it marks the folder complete). Shared by run and merge, so a merged
/// folder is made by the same code as a single-machine one.
int FinishRun(const experiment::ExperimentSpec& spec, const fs::path& dir, int refine, int threads,
              const std::string& started, const nlohmann::json& extra_manifest,
              const std::vector<std::string>& header) {
  std::ostringstream prov;
  prov << ProvenanceMarkdown(spec);
  const std::vector<compare::ResultRow> rows =
      compare::ParseResultsCsvFile((dir / "results.csv").string());
  compare::ReportContext ctx;
  if (refine > 0) {
    ctx.refined = RefineAnchorBoundaries(spec, rows, refine, threads);
    prov << "\nAnchor boundaries refined by " << refine
         << " bisection steps along wing amplitude per leg amplitude "
         << "(`refined_boundary_offset_deg` in agreement.json).\n";
  }
  prov << SettingsLine(spec);
  ctx.title = "selfright: " + spec.name;
  ctx.header = header;
  ctx.provenance_md = prov.str();
  ctx.energy_figures = spec.analysis.energy_figures;
  ctx.style = compare::FigureStyle{spec.output.figure_width_in, spec.output.figure_font_pt};
  // The explanation stage: the trials of each certain cell where the template differs, run again.
  ctx.explained = std::any_of(spec.engines.begin(), spec.engines.end(), model::IsAnchor);
  ctx.measured = spec.measured.attempts;
  ctx.measured_file = spec.measured.file;
  // The explanation stage and the HTML report's clickable map cells read single attempts only: a
  // copy without the repeated rows where there are any (a million-cell map is not held twice).
  std::vector<compare::ResultRow> single_copy;
  const bool repeated = std::any_of(rows.begin(), rows.end(), [](const compare::ResultRow& r) {
    return r.attempt == model::kRepeatedAttempt;
  });
  if (repeated) {
    std::copy_if(rows.begin(), rows.end(), std::back_inserter(single_copy),
                 [](const compare::ResultRow& r) { return r.attempt != model::kRepeatedAttempt; });
  }
  const std::vector<compare::ResultRow>& single = repeated ? single_copy : rows;
  if (ctx.explained) ctx.explanations = ExplainCells(spec, single);
  const compare::ReportFiles rep = compare::MakeReport(rows, ctx);
  WriteFigures(dir, rep.figures, spec.output);
  compare::WriteFileAtomic((dir / "agreement.json").string(), rep.agreement.dump(2) + "\n");
  compare::WriteFileAtomic((dir / "energy_comparison.csv").string(), rep.energy_csv);
  if (!rep.probabilities_csv.empty())
    compare::WriteFileAtomic((dir / "probabilities.csv").string(), rep.probabilities_csv);
  if (!rep.measured_csv.empty())
    compare::WriteFileAtomic((dir / "measured_comparison.csv").string(), rep.measured_csv);
  compare::WriteFileAtomic((dir / "report.md").string(), rep.markdown);
  {
    // report.html: the same, figures inline, map cells clickable.
    std::string config = JsonString(extra_manifest, "config");
    if (config == kEmbeddedConfigLabel) config.clear();  // the embedded default
    compare::WriteFileAtomic((dir / "report.html").string(),
                             compare::ReportHtml(rep.markdown, rep.figures, single, config));
  }
  // Each engine's model as the engine loads it, so its own tools can open what ran.
  for (const model::Engine e : spec.engines) {
    if (const EngineEntry& entry = RegistryEntry(e); entry.write_model)
      entry.write_model(spec, dir);
  }

  // Threshold checks (CI agreement tests): the template against each anchor, on the certain
  // cells unless the config says all.
  std::string threshold_lines;
  const int rc = CheckThresholds(spec, rep.agreement, &threshold_lines);
  const std::size_t n = model::CellCount(spec.grid);
  nlohmann::json manifest =
      compare::MakeManifest(BuildInfo(), spec, threads, started, compare::UtcNow(), n);
  manifest.update(extra_manifest);
  compare::WriteFileAtomic((dir / "manifest.json").string(), manifest.dump(2) + "\n");
  std::printf("%s", rep.summary.c_str());
  if (!threshold_lines.empty()) std::fprintf(stderr, "%s", threshold_lines.c_str());
  std::printf("%zu cells x %zu sweeps; report: %s\n", n, SweepsOf(spec).size(),
              (dir / "report.md").string().c_str());
  return rc;
}

}  // namespace selfright::app
