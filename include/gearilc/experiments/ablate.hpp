#pragma once
// The Table 2 ablation: the full model and six uncontrolled cases, each a change to the
// config. The published figures of each case live in data/reference.json under its key.

#include <functional>
#include <string>
#include <vector>

#include "gearilc/experiments/trial.hpp"

namespace gearilc {

struct AblationCase {
  std::string key;    // summary key, e.g. "no_tvms"
  std::string label;  // table label
  std::function<void(Config*)> apply;
  bool vibro_impact;  // undamped rows: only the regime is meaningful
};
const std::vector<AblationCase>& AblationCases();
// the trials in AblationCases() order, each named by its key
std::vector<TrialOutcome> RunAblation(const Config& config, bool check);

}  // namespace gearilc
