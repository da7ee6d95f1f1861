// `selfright run` with [analysis] kind = "validity": where the template holds. Each [grid.sweep]
// key (one of the template's approximations, relaxed in the anchors) is swept alone from the
// value the config gives it, as a full sweep in a folder of its own; then, per key, value, anchor,
// attempt and phase: the anchor map's signed boundary shift from that base, the cells it gains
// and loses, the anchor's own numerical uncertainty beside it, and the template's agreement with
// it on the cells the anchors are sure of; a figure per key and the keys ranked by shift.
#pragma once

#include "experiment/spec.h"
#include "run_job.h"

namespace selfright::app {

/// Runs the keys' sweeps into OUT/KEY/ and writes OUT/report.md, OUT/validity.json,
/// OUT/figures/validity_*.svg and OUT/manifest.json (last); exit code (1 when a key's sweep
/// failed a threshold). An anchor that cannot build one of a key's values (a rule of the config
/// refuses it) is left out of that key's sweep, and the report says which and why.
int Validity(const experiment::ExperimentSpec& spec, const RunOptions& opt);

}  // namespace selfright::app
