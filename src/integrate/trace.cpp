#include "gearilc/integrate/trace.hpp"

namespace gearilc {

void Trace::Reserve(std::size_t n) {
  for (auto* v : {&t_s, &x_rel_m, &v_rel_m_per_s, &theta_avg_rad, &omega_avg_rad_per_s, &x_gap_m,
                  &e_m, &k_t_N_per_m, &F_n_N, &F_mesh_N, &F_load_N, &F_c_N, &a_ctrl_rad_per_s2})
    v->reserve(n);
  I_c.reserve(n);
  s_c.reserve(n);
}

void MeshTrace::Reserve(std::size_t n) {
  for (auto* v : {&x_rel_m, &v_rel_m_per_s, &x_gap_m, &e_m, &k_t_N_per_m, &F_n_N, &F_mesh_N, &theta_avg_rad,
                  &omega_avg_rad_per_s})
    v->reserve(n);
  I_c.reserve(n);
  s_c.reserve(n);
}

void Trace::Append(double t, double x_rel, double v_rel, double theta, double omega, const Observation& o) {
  t_s.push_back(t);
  x_rel_m.push_back(x_rel);
  v_rel_m_per_s.push_back(v_rel);
  theta_avg_rad.push_back(theta);
  omega_avg_rad_per_s.push_back(omega);
  x_gap_m.push_back(o.x_gap_m);
  e_m.push_back(o.e_m);
  k_t_N_per_m.push_back(o.k_t_N_per_m);
  F_n_N.push_back(o.F_n_N);
  F_mesh_N.push_back(o.F_mesh_N);
  F_load_N.push_back(o.F_load_N);
  F_c_N.push_back(o.F_c_N);
  a_ctrl_rad_per_s2.push_back(0.0);
  I_c.push_back(o.I_c);
  s_c.push_back(o.s_c);
}

std::array<long, kNumEventKinds> TrialResult::EventCounts() const {
  std::array<long, kNumEventKinds> n{};
  for (const auto& e : events) ++n[static_cast<int>(e.kind)];
  return n;
}

}  // namespace gearilc
