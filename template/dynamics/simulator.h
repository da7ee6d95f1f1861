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
/// reason. `trajectory`, when given, receives one sample per integrator step and event. With
/// `control.wing_cycle_periods` it is a repeated trial (RunRepeatedTemplateTrial).
model::TrialResult RunTemplateTrial(const TrialSpec& spec,
                                    std::vector<model::TrajectorySample>* trajectory = nullptr);
/// Repeated attempts: one wing cycle after another until the robot rights itself or the cycles
/// run out (repeated.cpp says why each is the single attempt at its leg phase). The budget is the
/// first attempt's; `attempts` holds each one's phase, outcome and budget.
model::TrialResult RunRepeatedTemplateTrial(const TrialSpec& spec,
                                            std::vector<model::TrajectorySample>* trajectory);

}  // namespace selfright::tmpl
