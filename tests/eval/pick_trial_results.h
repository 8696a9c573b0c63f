// A pick trial's result as the eval tests start from it: criterion, outcome and detail set,
// every other field at its default.
#pragma once

#include <string>

#include "sim/pick/pick_trial.h"

namespace binpick::eval {

inline sim::PickTrialResult MakePickResult(const std::string& criterion, sim::PickOutcome outcome,
                                           const std::string& detail = "") {
  sim::PickTrialResult r;
  r.criterion = criterion;
  r.outcome = outcome;
  r.detail = detail;
  return r;
}

}  // namespace binpick::eval
