#include "gearilc/model/plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gearilc/model/mesh_stiffness.hpp"

namespace gearilc {

namespace {

// the thresholds, each a parameter of this file with its source beside it
constexpr double kMinNaturalHz = 50.0;      // below: a soft spring, not a steel or polymer mesh
constexpr double kMaxNaturalHz = 50000.0;   // above: a mesh far stiffer, or a pair far lighter, than any gear
constexpr double kMaxDampingRatio = 0.5;    // mesh damping ratios are 0.01-0.2 in the literature
constexpr double kMinDeflectionUm = 1e-3;   // a nanometre of static deflection: no load, or stiffness typed too high
constexpr double kMinBacklashUm = 0.01;     // a hundredth of a micrometre: metres typed as um?
constexpr double kMinTableStiffness = 1e7;  // N/m: below any metal gear's mesh; N/um typed as N/m?
constexpr double kMaxTableStiffness = 1e11; // N/m: above ISO 6336's c_gamma_alpha b for a 5 m face

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

const std::vector<PlausibilityRule>& PlausibilityRules() {
  static const std::vector<PlausibilityRule> rules = {
      {"natural_frequency", "stiffness.mean_N_per_m", "f_n below 50 Hz or above 50 kHz",
       "spur-gear mesh modes lie between a few hundred Hz and about 20 kHz (Kahraman and Singh 1990; "
       "Parker, Vijayakar and Imajo 2000); outside, the stiffness or an inertia has the wrong unit"},
      {"damping_ratio", "contact.damping_N_s_per_m", "damping ratio above 0.5",
       "mesh damping ratios are 0.01 to 0.2 (Kahraman and Singh 1990; Li and Kahraman 2011); above 0.5 the mesh "
       "barely vibrates"},
      {"deflection_vs_backlash", "contact.half_backlash_um", "static deflection above the half backlash",
       "a loaded mesh deflects a few um, backlash is tens to hundreds of um (DIN 3967): a deflection beyond "
       "the half backlash means a mesh far too soft or a backlash typed in the wrong unit"},
      {"deflection_tiny", "load.static_N", "static deflection below 1e-3 um",
       "a nanometre under the static load: the load is nearly zero or the stiffness far too high"},
      {"backlash_tiny", "contact.half_backlash_um", "half backlash above 0 but below 0.01 um",
       "no gear is cut to 10 nm of backlash: metres typed as um (0.00015 for 150 um)?"},
      {"table_stiffness", "stiffness.table_file", "a stiffness table's mean below 1e7 or above 1e11 N/m",
       "ISO 6336-1 gives c_gamma_alpha about 2e10 N/m per metre of face width, so 1e8 to 1e10 N/m for real "
       "faces: a table far off was given in N/um or N/mm?"},
  };
  return rules;
}

PlausibilityReport CheckPlausibility(const GearParams& g, const Task& task) {
  PlausibilityReport r;
  const double k = ModelMeanStiffness(g);
  const double rp = g.module_m * g.teeth_pinion / 2.0 * std::cos(g.pressure_angle_rad);
  const double rg = g.module_m * g.teeth_gear / 2.0 * std::cos(g.pressure_angle_rad);
  const double Jp = g.inertia_pinion_kg_m2, Jg = g.inertia_gear_kg_m2;
  const double m = Jp * Jg / (Jp * rg * rg + Jg * rp * rp);
  r.mean_stiffness_N_per_m = k;
  r.equivalent_mass_kg = m;
  r.natural_frequency_Hz = std::sqrt(k / m) / (2.0 * M_PI);
  r.damping_ratio = g.contact_damping_N_s_per_m / (2.0 * std::sqrt(k * m));
  r.static_deflection_um = std::fabs(g.static_load_N) / k * 1e6;
  r.half_backlash_um = g.half_backlash_m * 1e6;
  // the task's speed over the trial, on a grid fine enough for its pieces
  double lo = 1e300, hi = 0.0;
  const int n = 2000;
  for (int i = 0; i <= n; ++i) {
    const double w = std::fabs(task.SpeedAt(task.horizon_s * i / n));
    lo = std::min(lo, w);
    hi = std::max(hi, w);
  }
  r.mesh_frequency_min_Hz = g.teeth_pinion * lo / (2.0 * M_PI);
  r.mesh_frequency_max_Hz = g.teeth_pinion * hi / (2.0 * M_PI);

  auto warn = [&](const char* rule, const std::string& key, const std::string& msg) {
    r.warnings.push_back({rule, key, msg});
  };
  const double fn = r.natural_frequency_Hz;
  if (fn < kMinNaturalHz || fn > kMaxNaturalHz)
    warn("natural_frequency", g.stiffness_model == StiffnessModel::kTable ? "stiffness.table_file" : "stiffness.mean_N_per_m",
         "the mesh natural frequency is " + Num(fn) + " Hz (k_m " + Num(k) + " N/m, m_eq " + Num(m) +
             " kg), outside 50 Hz .. 50 kHz: is the stiffness in N/m and are the inertias in kg m2?");
  if (r.damping_ratio > kMaxDampingRatio)
    warn("damping_ratio", "contact.damping_N_s_per_m",
         "the mesh damping ratio is " + Num(r.damping_ratio) + " (above 0.5; gear meshes have 0.01 to 0.2): is "
         "the damping in N s/m and the stiffness in N/m?");
  if (g.half_backlash_m > 0.0 && r.half_backlash_um < kMinBacklashUm)
    warn("backlash_tiny", "contact.half_backlash_um",
         "the half backlash is " + Num(r.half_backlash_um) + " um: no gear is cut that fine; metres typed as um?");
  else if (g.half_backlash_m > 0.0 && r.static_deflection_um > r.half_backlash_um)
    warn("deflection_vs_backlash", "contact.half_backlash_um",
         "the static deflection (" + Num(r.static_deflection_um) + " um) exceeds the half backlash (" +
             Num(r.half_backlash_um) + " um): a mesh that soft, or a backlash that small, is not a real gear pair");
  if (g.static_load_N != 0.0 && r.static_deflection_um < kMinDeflectionUm)
    warn("deflection_tiny", "load.static_N",
         "the static deflection is " + Num(r.static_deflection_um) + " um (below 1e-3 um): is the load in N and "
         "the stiffness in N/m?");
  if (g.stiffness_model == StiffnessModel::kTable && (k < kMinTableStiffness || k > kMaxTableStiffness))
    warn("table_stiffness", "stiffness.table_file",
         "the stiffness table's mean is " + Num(k) + " N/m, outside 1e7 .. 1e11 N/m" +
             (k < kMinTableStiffness ? ": did you give N/um (multiply by 1e6) or N/mm (by 1e3)?" : ": is it in N/m?"));
  return r;
}

std::string PlausibilityReport::Brief() const {
  std::string s = "f_n " + Num(natural_frequency_Hz) + " Hz, damping ratio " + Num(damping_ratio) +
                  ", static deflection " + Num(static_deflection_um) + " um against a half backlash of " +
                  Num(half_backlash_um) + " um, mesh frequency " + Num(mesh_frequency_min_Hz) + " .. " +
                  Num(mesh_frequency_max_Hz) + " Hz";
  if (mesh_frequency_max_Hz < natural_frequency_Hz) s += " (below f_n)";
  else if (mesh_frequency_min_Hz > natural_frequency_Hz) s += " (above f_n)";
  else s += " (it crosses f_n: a resonance pass)";
  return s;
}

}  // namespace gearilc
