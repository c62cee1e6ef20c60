#pragma once
// The mesh law as pure functions of the state (Eq. 5-14): phase-domain stiffness, the
// transmission error, the backlash dead zone and the unilateral contact force. These
// are the reference the physics tests pin; the plant's fixed-mode right-hand side uses
// the same pieces without any sign test.

#include <algorithm>
#include <cmath>
#include <vector>

#include "gearilc/model/params.hpp"

namespace gearilc::mesh {

// unclipped phase-domain stiffness k_raw(phi_k) (Eq. 6)
inline double RawStiffness(const GearParams& g, double phi_k) {
  double k = g.mesh_stiffness_N_per_m;
  for (const auto& h : g.harmonics) k += h.amplitude_N_per_m * std::cos(h.order * phi_k + h.phase_rad);
  return k;
}

// floor k_min = ratio * k_m (Eq. 7); -inf ratio means the floor is switched off
inline double StiffnessFloor(const GearParams& g) {
  return g.stiffness_floor_ratio * g.mesh_stiffness_N_per_m;
}

// bounded stiffness k_t (Eq. 7)
inline double Stiffness(const GearParams& g, double phi_k) {
  return std::max(RawStiffness(g, phi_k), StiffnessFloor(g));
}

// TVMS phase from the reconstructed pinion angle (Eq. 5), x_rel used as it is
inline double StiffnessPhase(const GearParams& g, const Derived& d, double theta_avg, double x_rel) {
  return g.teeth_pinion * (theta_avg + x_rel / (d.base_radius_pinion_m + d.base_radius_gear_m));
}

// TE phase from the mean angle (Eq. 8)
inline double TePhase(const GearParams& g, double theta_avg) { return g.teeth_pinion * theta_avg; }

// e(t) and its rate (Eq. 8)
inline double Te(const GearParams& g, double theta_avg) {
  return g.te_amplitude_m * std::sin(TePhase(g, theta_avg));
}
inline double TeRate(const GearParams& g, double theta_avg, double omega_avg) {
  return g.te_amplitude_m * g.teeth_pinion * omega_avg * std::cos(TePhase(g, theta_avg));
}

// dead-zone output f_b (Eq. 10)
inline double DeadZone(double x_gap, double b_half) {
  if (x_gap > b_half) return x_gap - b_half;
  if (x_gap < -b_half) return x_gap + b_half;
  return 0.0;
}

// everything Eq. 11-14 says about one instant
struct ContactState {
  int I_c = 0;        // contact flag
  int s_c = 0;        // active flank, sign(f_b)
  double delta_m = 0.0;      // compression |f_b|
  double delta_rate_m_per_s = 0.0;
  double trial_force_N = 0.0;  // k_t delta + c_eff delta_dot, before the clip
  double F_n_N = 0.0;          // normal force >= 0
  double F_mesh_N = 0.0;       // signed mesh force s_c F_n
};

// the unilateral contact law with sign tests, as the paper writes it (reference form)
inline ContactState UnilateralContact(double x_gap, double x_gap_rate, double b_half, double k_t,
                                      double c_m, double c_sep) {
  ContactState c;
  const double fb = DeadZone(x_gap, b_half);
  c.I_c = std::fabs(x_gap) > b_half ? 1 : 0;
  c.s_c = fb > 0 ? 1 : (fb < 0 ? -1 : 0);
  c.delta_m = std::fabs(fb);
  c.delta_rate_m_per_s = c.s_c * x_gap_rate;
  const double c_eff = c.I_c ? c_m : c_sep;
  c.trial_force_N = k_t * c.delta_m + c_eff * c.delta_rate_m_per_s;
  c.F_n_N = c.I_c * std::max(0.0, c.trial_force_N);
  c.F_mesh_N = c.s_c * c.F_n_N;
  return c;
}

// the equivalent line-of-action load (Eq. 3), F_dist = 0
inline double Load(const GearParams& g, double omega_avg) {
  return g.static_load_N + g.speed_linear_N_s_per_rad * omega_avg +
         g.speed_quadratic_N_s2_per_rad2 * omega_avg * std::fabs(omega_avg);
}

}  // namespace gearilc::mesh
