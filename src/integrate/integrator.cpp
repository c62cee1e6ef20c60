#include <algorithm>
#include <cstdio>

#include "gearilc/integrate/cvode_stepper.hpp"
#include "gearilc/integrate/rk4_stepper.hpp"
#include "gearilc/integrate/segment_driver.hpp"

namespace gearilc {

void Trace::Reserve(std::size_t n) {
  for (auto* v : {&t_s, &x_rel_m, &v_rel_m_per_s, &theta_avg_rad, &omega_avg_rad_per_s, &x_gap_m,
                  &e_m, &k_t_N_per_m, &F_n_N, &F_mesh_N, &F_load_N, &F_c_N, &a_ctrl_rad_per_s2})
    v->reserve(n);
  I_c.reserve(n);
  s_c.reserve(n);
}

void Trace::Append(double t, const State& x, const Observation& o) {
  t_s.push_back(t);
  x_rel_m.push_back(x[0]);
  v_rel_m_per_s.push_back(x[1]);
  theta_avg_rad.push_back(x[2]);
  omega_avg_rad_per_s.push_back(x[3]);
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

namespace {
std::string DescribeFailure(const std::string& what, double t, const State& x, const Mode& m) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s at t = %.9f s; state x_rel = %.6f um, v_rel = %.6g m/s, theta_avg = %.6f rad, "
                "omega_avg = %.6f rad/s; mode flank %+d%s%s",
                what.c_str(), t, x[0] * 1e6, x[1], x[2], x[3], static_cast<int>(m.flank),
                m.clipped ? " clipped" : "", m.floored ? " floored" : "");
  return buf;
}
}  // namespace

SolverFailure::SolverFailure(const std::string& what, double t_s, const State& x, const Mode& mode)
    : std::runtime_error(DescribeFailure(what, t_s, x, mode)), t_s_(t_s), x_(x), mode_(mode) {}

TrialResult SimulateTrial(const Plant& plant, const Sampling& sampling, const Numerics& numerics,
                          const TrialInput& input) {
  if (numerics.integrator == IntegratorKind::kRk4) return RunRk4(plant, sampling, numerics, input);
  return RunCvode(plant, sampling, numerics, input);
}

TrialResult RunCvode(const Plant& plant, const Sampling& sampling, const Numerics& numerics,
                     const TrialInput& input) {
  auto stepper = MakeCvodeStepper(numerics);
  return DriveTrial(plant, sampling, numerics, input, stepper.get(), numerics.zoh_split);
}

// RK4 steps on the sample grid in direct coordinates: the held input never splits a step
TrialResult RunRk4(const Plant& plant, const Sampling& sampling, const Numerics& numerics,
                   const TrialInput& input) {
  auto stepper = MakeRk4Stepper(sampling, numerics);
  return DriveTrial(plant, sampling, numerics, input, stepper.get(), false);
}

}  // namespace gearilc
