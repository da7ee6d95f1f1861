// Names of trial outcomes and event kinds.
#include "trial_result.h"

namespace selfright::model {

const char* OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kSuccess:
      return "success";
    case Outcome::kSuccessWhileClosing:
      return "success_while_closing";
    case Outcome::kFailure:
      return "failure";
    case Outcome::kEventCap:
      return "event_cap";
    case Outcome::kNumericalFault:
      return "numerical_fault";
  }
  return "?";
}

const char* EventKindName(EventKind k) {
  switch (k) {
    case EventKind::kCollision:
      return "collision";
    case EventKind::kLiftoff:
      return "liftoff";
    case EventKind::kSlip:
      return "slip";
    case EventKind::kSlideStop:
      return "slide_stop";
    case EventKind::kContactMode:
      return "contact_mode";
    case EventKind::kPainleveJam:
      return "painleve_jam";
    case EventKind::kWingStart:
      return "wing_start";
    case EventKind::kWingStop:
      return "wing_stop";
    case EventKind::kWingCloseStart:
      return "wing_close_start";
    case EventKind::kWingCloseStop:
      return "wing_close_stop";
    case EventKind::kLegStart:
      return "leg_start";
    case EventKind::kLegStop:
      return "leg_stop";
    case EventKind::kContactOnset:
      return "contact_onset";
  }
  return "?";
}

}  // namespace selfright::model
