#include "explain_stage.h"

#include <cmath>
#include <map>
#include <string>

#include "engine_registry.h"
#include "experiment/config.h"
#include "model/grid.h"

namespace selfright::app {

std::vector<compare::CounterfactualRun> RunCounterfactuals(
    const experiment::ExperimentSpec& spec, const std::vector<compare::ExplainRun>& runs) {
  // Each cause a rerun without its mechanism tests.
  std::vector<compare::CounterfactualRun> reruns;
  for (const compare::Counterfactual& c : compare::CounterfactualsFor(spec, runs)) {
    experiment::ExperimentSpec e = spec;
    experiment::SetKeyText(e, c.key, c.value);
    reruns.push_back({c, RunEngineTrial(c.engine, e, e.point, nullptr)});
  }
  return reruns;
}

compare::Explanation ExplainPoint(const experiment::ExperimentSpec& spec,
                                  const std::vector<model::Engine>& anchors,
                                  const compare::LiftoffsOnGrid& grid) {
  std::vector<compare::ExplainRun> runs(1 + anchors.size());
  runs[0].engine = model::Engine::kTemplate;
  for (std::size_t i = 0; i < anchors.size(); ++i) runs[i + 1].engine = anchors[i];
  for (compare::ExplainRun& r : runs)
    r.result = RunEngineTrial(r.engine, spec, spec.point, &r.trajectory);
  return compare::Explain(spec, runs, RunCounterfactuals(spec, runs), grid);
}

std::vector<compare::CellExplanation> ExplainCells(const experiment::ExperimentSpec& spec,
                                                   const std::vector<compare::ResultRow>& rows) {
  std::vector<model::Engine> anchors;
  for (const model::Engine e : spec.engines) {
    if (model::IsAnchor(e)) anchors.push_back(e);
  }
  std::vector<compare::CellExplanation> out;
  if (anchors.empty()) return out;
  // Each anchor's lift-offs over the grid's trials, per attempt: what a cell's count ranks against.
  std::map<std::string, compare::LiftoffsOnGrid> grid;
  for (const compare::ResultRow& r : rows) {
    if (r.variant.empty() && !std::isnan(r.tip_liftoffs))
      grid[r.attempt][r.engine].push_back(r.tip_liftoffs);
  }
  for (const compare::CellToExplain& c : compare::CellsToExplain(rows)) {
    experiment::ExperimentSpec e = experiment::SpecForCell(spec, c.cell);
    e.control.single_stroke = c.attempt == model::Name(model::Attempt::kSingleStroke);
    e.point = model::CellPoint(spec.grid, c.cell);
    const compare::Explanation x = ExplainPoint(e, anchors, grid[c.attempt]);
    out.push_back({c, x.json["cause"].get<std::string>(), compare::ExplanationLine(x), x.json});
  }
  return out;
}

}  // namespace selfright::app
