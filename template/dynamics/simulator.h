// The template's hybrid simulation of one trial (Sec. IV) with its energy budget (Sec. V).
#pragma once

#include <vector>

#include "model/experiment.h"
#include "model/trial_result.h"

namespace selfright::tmpl {

/// Everything one template trial needs.
struct TrialSpec {
  model::RobotParams robot;
  model::ActuationParams actuation;
  model::TrialPoint point;
  model::TemplateSettings settings;
  model::ControlSettings control;
};

/// Runs one trial. Never throws for numerical trouble: it is reported as an outcome with a
/// reason. `trajectory`, when given, receives one sample per integrator step and event.
model::TrialResult RunTemplateTrial(const TrialSpec& spec,
                                    std::vector<model::TrajectorySample>* trajectory = nullptr);

}  // namespace selfright::tmpl
