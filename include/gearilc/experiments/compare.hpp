#pragma once
// The actuation-channel comparison of section 3.5: no control, positional PID and
// incremental PID in the mean-speed channel, and CF-ILC in the line-of-action channel, on
// the same contact model, initial state, task and windows.

#include <string>
#include <vector>

#include "gearilc/experiments/learning.hpp"

namespace gearilc {

struct ControllerOutcome {
  std::string key;    // no_control, pid, incremental_pid, cf_ilc
  std::string label;
  TrialOutcome trial;  // for CF-ILC: the trade-off trial
  double dte_suppression_pct = 0, force_suppression_pct = 0;  // against no control
  double peak_ratio = 0;      // PID: peak |a| / bound (Fig. 9b); CF-ILC: peak |u| / u_max (Fig. 9c)
  double max_speed_deviation_rad_per_s = 0;  // max |omega - omega_task|: what the PID cost the task
};

struct CompareResult {
  std::vector<ControllerOutcome> rows;
  LearningRun learning;  // the CF-ILC run behind the cf_ilc row
};

// the comparators of section 3.5 on a learning problem: no control, the two speed-channel
// PIDs (options) and the CF-ILC trade-off trial
CompareResult RunCompare(const LearningProblem& problem, const CompareOptions& options);

}  // namespace gearilc
