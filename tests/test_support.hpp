#pragma once
// Shared by the tests: the nominal config from the source tree, and small config edits.

#include <fstream>
#include <iterator>
#include <string>

#include "gearilc/io/config.hpp"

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
// a small drivetrain with every kind of signal: two meshes, a shaft, a body on a bearing
// (translation columns) and one without; 10 ms
inline Config SmallDrivetrain() {
  return LoadConfigFromString(R"(
drivetrain:
  bodies:
    - {name: motor, inertia_kg_m2: 0.05}
    - {name: p1, inertia_kg_m2: 0.0280625, mass_kg: 3.0}
    - {name: g1, inertia_kg_m2: 0.11225}
    - {name: g2, inertia_kg_m2: 0.2}
  shafts: [{name: s1, from: motor, to: p1, stiffness_N_m_per_rad: 2.0e5, damping_N_m_s_per_rad: 2.0}]
  bearings: [{body: p1, stiffness_N_per_m: 5.0e8, damping_N_s_per_m: 500.0}]
  meshes:
    - name: stage1
      pinion: p1
      gear: g1
      geometry: {module_mm: 3, teeth_pinion: 25, teeth_gear: 50, pressure_angle_deg: 20}
      stiffness: {mean_N_per_m: 2.5e8, harmonics: [{order: 1, amplitude_ratio: 0.05, phase_rad: 0.3}]}
      transmission_error: {amplitude_um: 20}
      contact: {half_backlash_um: 150, damping_N_s_per_m: 4783}
    - name: stage2
      pinion: g1
      gear: g2
      geometry: {module_mm: 3, teeth_pinion: 50, teeth_gear: 70, pressure_angle_deg: 20}
      stiffness: {mean_N_per_m: 3.0e8}
      transmission_error: {amplitude_um: 10}
      contact: {half_backlash_um: 100, damping_N_s_per_m: 5000}
  drive: {body: motor, kind: body}
  loads: [{body: g2, torque_N_m: 200.0}]
task: {profile: constant, speed_rpm: 600, horizon_s: 0.01}
windows: {mid_start_s: 0, mid_end_s: 0.01, steady_start_s: 0}
learning: {trials: 0}
)", "small_drivetrain.yaml");
}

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
