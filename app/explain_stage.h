// The explanation stage of a run, and `selfright explain`'s trials: the trials of a point run
// again by every engine (with trajectories), handed to compare::Explain, which reads them.
#pragma once

#include <vector>

#include "compare/explain.h"
#include "compare/report.h"
#include "compare/results.h"
#include "experiment/spec.h"

namespace selfright::app {

/// The counterfactual reruns that test the causes of `runs` (runs[0] the template), each one trial
/// with its one setting changed (compare::CounterfactualsFor).
std::vector<compare::CounterfactualRun> RunCounterfactuals(
    const experiment::ExperimentSpec& spec, const std::vector<compare::ExplainRun>& runs);

/// Runs the trials at spec.point (the template first, then `anchors`) and the counterfactuals
/// that test their causes, and explains them; `grid` ranks their counts (compare::Explain).
compare::Explanation ExplainPoint(const experiment::ExperimentSpec& spec,
                                  const std::vector<model::Engine>& anchors,
                                  const compare::LiftoffsOnGrid& grid = {});

/// The stage between a run's trials and its report: every cell the report's "Why they differ"
/// lists (compare::CellsToExplain), its trials run again and explained, in the report's order.
/// None when the run has no anchor.
std::vector<compare::CellExplanation> ExplainCells(const experiment::ExperimentSpec& spec,
                                                   const std::vector<compare::ResultRow>& rows);

}  // namespace selfright::app
