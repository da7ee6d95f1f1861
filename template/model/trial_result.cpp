// Names of trial outcomes.
#include "trial_result.h"

namespace selfright::model {

const char* OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kSuccess: return "success";
    case Outcome::kSuccessWhileClosing: return "success_while_closing";
    case Outcome::kFailure: return "failure";
    case Outcome::kEventCap: return "event_cap";
    case Outcome::kNumericalFault: return "numerical_fault";
  }
  return "?";
}

}  // namespace selfright::model
