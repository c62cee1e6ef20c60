#pragma once
// Plausibility: the derived quantities a gear dynamicist checks first (f_n, the damping
// ratio, the static deflection against the backlash, the task's mesh-frequency range against
// f_n), and warnings where they are implausible for a gear pair, naming the key and the
// likely cause (a unit slip: N/um typed for N/m, metres for um). Every value the ranges of
// the key table allow still runs; these only catch a wrong unit before it becomes a
// plausible-looking number. The rules and their sources are PlausibilityRules(), from which
// docs/config.md's section is generated.

#include <string>
#include <vector>

#include "gearilc/model/params.hpp"

namespace gearilc {

struct PlausibilityRule {
  std::string name;       // "natural_frequency"
  std::string key;        // the key a warning names first
  std::string threshold;  // "below 50 Hz or above 50 kHz"
  std::string reason;     // why, with its source
};
const std::vector<PlausibilityRule>& PlausibilityRules();

struct PlausibilityWarning {
  std::string rule, key, message;
};

struct PlausibilityReport {
  double mean_stiffness_N_per_m = 0.0;  // the stiffness model's period mean k_m
  double equivalent_mass_kg = 0.0;
  double natural_frequency_Hz = 0.0;    // sqrt(k_m / m_eq) / 2 pi
  double damping_ratio = 0.0;           // c_m / (2 sqrt(k_m m_eq))
  double static_deflection_um = 0.0;    // |F_static| / k_m
  double half_backlash_um = 0.0;
  double mesh_frequency_min_Hz = 0.0, mesh_frequency_max_Hz = 0.0;  // Z_p |omega| / 2 pi over [0, T]
  std::vector<PlausibilityWarning> warnings;
  // one line: "f_n 1612 Hz, damping ratio 0.045, ..."
  std::string Brief() const;
};

// the effective gear (terms applied) and its task
PlausibilityReport CheckPlausibility(const GearParams& effective_gear, const Task& task);

}  // namespace gearilc
