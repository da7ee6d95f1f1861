#include "explain_stage.h"

#include "engine_registry.h"
#include "experiment/config.h"
#include "model/grid.h"

namespace selfright::app {

compare::Explanation ExplainPoint(const experiment::ExperimentSpec& spec,
                                  const std::vector<model::Engine>& anchors) {
  std::vector<compare::ExplainRun> runs(1 + anchors.size());
  runs[0].engine = model::Engine::kTemplate;
  for (std::size_t i = 0; i < anchors.size(); ++i) runs[i + 1].engine = anchors[i];
  for (compare::ExplainRun& r : runs)
    r.result = RunEngineTrial(r.engine, spec, spec.point, &r.trajectory);
  // Each cause a rerun without its mechanism tests.
  std::vector<compare::CounterfactualRun> reruns;
  for (const compare::Counterfactual& c : compare::CounterfactualsFor(spec, runs)) {
    experiment::ExperimentSpec e = spec;
    experiment::SetKeyText(e, c.key, c.value);
    reruns.push_back({c, RunEngineTrial(c.engine, e, e.point, nullptr)});
  }
  return compare::Explain(spec, runs, reruns);
}

std::vector<compare::CellExplanation> ExplainCells(const experiment::ExperimentSpec& spec,
                                                   const std::vector<compare::ResultRow>& rows) {
  std::vector<model::Engine> anchors;
  for (const model::Engine e : spec.engines) {
    if (model::IsAnchor(e)) anchors.push_back(e);
  }
  std::vector<compare::CellExplanation> out;
  if (anchors.empty()) return out;
  for (const compare::CellToExplain& c : compare::CellsToExplain(rows)) {
    experiment::ExperimentSpec e = experiment::SpecForCell(spec, c.cell);
    e.control.single_stroke = c.attempt == model::Name(model::Attempt::kSingleStroke);
    e.point = model::CellPoint(spec.grid, c.cell);
    const compare::Explanation x = ExplainPoint(e, anchors);
    out.push_back({c, x.json["cause"].get<std::string>(), compare::ExplanationLine(x), x.json});
  }
  return out;
}

}  // namespace selfright::app
