// `selfright run` for the analyses that are not engine-vs-engine sweeps:
// [analysis] kind = "barrier_map" (Fig. 4B), "energy_landscape" (Fig. 5), "design" (Sec. VII).
#pragma once

#include "experiment/spec.h"
#include "run_job.h"

namespace selfright::app {

/// Writes the analysis' results folder (tables, figures/*.svg, report.md, then manifest.json
/// last); exit code. Throws InputError for a folder that cannot be used.
int RunAnalysisJob(const experiment::ExperimentSpec& spec, const RunOptions& opt);

/// Potential energy of the template resting on its lower wing tip at body roll `roll` with the
/// given wing and leg angles (the landscape of Fig. 5), in J, zero at the tips' height; plus
/// `wing_mass` per wing at mid-wing (the anchor's rods) and `leg_link_mass` at mid-leg (an
/// anchor's leg link).
double LandscapePotential(const model::RobotParams& robot, double theta_w, double theta_l,
                          double roll, double wing_mass = 0.0, double leg_link_mass = 0.0);

}  // namespace selfright::app
