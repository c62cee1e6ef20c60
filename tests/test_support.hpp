#pragma once
// Shared by the tests: the nominal config from the source tree, and small config edits.

#include <fstream>
#include <iterator>
#include <string>

#include "gearilc/config/config.hpp"

#ifndef GEARSIM_SOURCE_DIR
#error "GEARSIM_SOURCE_DIR must be defined by the build"
#endif

namespace gearilc::testing {

inline std::string SourcePath(const std::string& rel) { return std::string(GEARSIM_SOURCE_DIR) + "/" + rel; }
// a file of the source tree, whole
inline std::string ReadSource(const std::string& rel) {
  std::ifstream in(SourcePath(rel));
  return std::string(std::istreambuf_iterator<char>(in), {});
}
inline Config Nominal() { return LoadConfig(SourcePath("configs/nominal.yaml")); }

// a plant reduced to a linear oscillator or a free particle: no TE, no TVMS, no speed terms
inline Config Reduced() {
  Config c = Nominal();
  c.terms.tvms = false;
  c.terms.transmission_error = false;
  c.terms.speed_resistance = false;
  return c;
}

// the mesh as a linear oscillator in x_rel: the two-sided law, no backlash, no TVMS, no TE,
// no speed terms, at a constant speed (so the phases turn)
inline Config LinearOscillator(double speed_rad_per_s) {
  Config c = Nominal();
  c.terms.backlash = false;
  c.terms.tvms = false;
  c.terms.transmission_error = false;
  c.terms.speed_resistance = false;
  c.gear.contact_law = "linear";
  c.task.profile = SpeedProfile::kConstant;
  c.task.speed_rad_per_s = speed_rad_per_s;
  return c;
}

}  // namespace gearilc::testing
