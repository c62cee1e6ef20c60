#include "gearilc/experiments/ablate.hpp"

namespace gearilc {

const std::vector<AblationCase>& AblationCases() {
  // the published figures of each case are in data/reference.json under its key
  static const std::vector<AblationCase> cases = {
      {"full", "Full model, no control", [](Config*) {}, false},
      {"no_backlash", "No backlash", [](Config* c) { c->terms.backlash = false; }, false},
      {"no_contact_nonlinearity", "No contact nonlinearity",
       [](Config* c) {
         c->terms.backlash = false;
         c->gear.contact_law = "linear";
       }, false},
      {"no_tvms", "No TVMS", [](Config* c) { c->terms.tvms = false; }, false},
      {"no_contact_damping", "No contact damping", [](Config* c) { c->terms.contact_damping = false; }, true},
      {"no_speed_resistance", "No speed-dependent resistance",
       [](Config* c) { c->terms.speed_resistance = false; }, false},
      {"combined_removal", "Combined removal",
       [](Config* c) {
         c->terms.contact_damping = false;
         c->terms.speed_resistance = false;
       }, true},
  };
  return cases;
}

std::vector<TrialOutcome> RunAblation(const Config& config, bool check) {
  std::vector<TrialOutcome> out;
  for (const auto& c : AblationCases()) {
    Config cfg = config;
    c.apply(&cfg);
    out.push_back(RunTrial(cfg, c.key, check));
  }
  return out;
}

}  // namespace gearilc
