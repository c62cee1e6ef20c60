#include "gearilc/model/plant.hpp"

#include <cmath>
#include <cstdio>

#include "gearilc/integrate/trace.hpp"

namespace gearilc {

Plant::Plant(const GearParams& gear, const Task& task)
    : mesh_(gear), task_(task), dist_(gear.disturbance), segments_(task_.Segments()) {
  for (const auto& s : segments_) stage_accel_.push_back(s.accel_rad_per_s2);
}

// Eq. 16: preload equilibrium on the loaded flank; a task that starts moving starts with
// the load of its initial speed and the gap rate at zero
State Plant::InitialState4() const {
  const GearParams& g = gear();
  const double omega0 = segments_.front().speed0_rad_per_s;
  State x0{derived().x_bias_m, 0.0, 0.0, omega0};
  if (omega0 == 0.0 && mesh_.single_te()) return x0;  // the paper's start: e(0) = 0, at rest
  const double F0 = mesh::Load(g, omega0);
  const double sgn = F0 > 0 ? 1.0 : -1.0;
  double e, e_rate;
  mesh_.Te(x0[2], x0[3], &e, &e_rate);
  x0[0] = e + sgn * (g.half_backlash_m + std::fabs(F0) / g.mesh_stiffness_N_per_m);
  x0[1] = e_rate;
  return x0;
}

StateVector Plant::InitialState() const {
  const State x = InitialState4();
  return {x.begin(), x.end()};
}

// Eq. 4 in a fixed mode and stage
void Plant::Rhs(double t, const State& x, const Mode& mode, const Piece& piece, const HeldInput& held,
                State* dxdt) const {
  double k_t, x_gap, x_gap_rate, trial;
  const double F_mesh = mesh_.Force(Kin(x), mode, &k_t, &x_gap, &x_gap_rate, &trial);
  double F_load = mesh::Load(gear(), x[3]);
  if (!dist_.empty()) F_load += piece.F_dist_N + (dist_.has_smooth() ? dist_.Smooth(t, x[2]) : 0.0);
  (*dxdt)[0] = x[1];
  (*dxdt)[1] = (F_load + held.F_c_N - F_mesh) / derived().equivalent_mass_kg;
  (*dxdt)[2] = x[3];
  (*dxdt)[3] = stage_accel_[static_cast<std::size_t>(piece.stage)] + held.a_extra_rad_per_s2;
}

void Plant::Rhs(double t, std::span<const double> x, const Modes& modes, const Piece& piece, const HeldInput& held,
                std::span<double> dxdt) const {
  State dx;
  Rhs(t, ToState(x), modes[0], piece, held, &dx);
  for (int i = 0; i < 4; ++i) dxdt[static_cast<std::size_t>(i)] = dx[static_cast<std::size_t>(i)];
}

void Plant::EvalWitnesses(std::span<const double> x, const Modes& modes, std::span<double> g) const {
  PerSurface<double> w;
  Witnesses(ToState(x), modes[0], &w);
  for (Surface s : kSurfaces) g[static_cast<std::size_t>(s)] = w[s];
}

void Plant::Directions(const Modes& modes, std::span<Direction> dir) const {
  const auto d = Directions(modes[0]);
  for (Surface s : kSurfaces) dir[static_cast<std::size_t>(s)] = d[s];
}

Impact Plant::ImpactAt(std::span<const double> x, int, Flank flank) const {
  Impact i;
  i.approach_velocity_m_per_s = ApproachVelocity(ToState(x), flank);
  i.impact_energy_J = 0.5 * derived().equivalent_mass_kg * i.approach_velocity_m_per_s * i.approach_velocity_m_per_s;
  return i;
}

SplitReference Plant::Reference() const {
  SplitReference r{derived().equivalent_mass_kg, gear().mesh_stiffness_N_per_m, gear().contact_damping_N_s_per_m,
                   {{0, 1.0}}, {}};
  // the harmonic stiffness at the task's rigid angle: what the split reference may follow
  r.along = StiffnessAlongTask(gear(), derived(), derived().x_bias_m, segments_, task_.horizon_s);
  return r;
}

Observation Plant::Observe(double t, const State& x, const Mode& mode, double F_c_N) const {
  Observation o{};
  mesh_.Observe(Kin(x), mode, &o);
  o.F_load_N = mesh::Load(gear(), x[3]);
  if (!dist_.empty()) o.F_load_N += dist_.At(t, x[2]);
  o.F_c_N = F_c_N;
  return o;
}

void Plant::Record(double t, std::span<const double> x, const Modes& modes, double F_c_N, Trace* trace) const {
  const State s = ToState(x);
  trace->Append(t, s[0], s[1], s[2], s[3], Observe(t, s, modes[0], F_c_N));
}

void Plant::ReserveRecord(std::size_t n, Trace* trace) const { trace->Reserve(n); }

std::string Plant::Describe(std::span<const double> x, const Modes& modes) const {
  return DescribePairState(ToState(x), modes.empty() ? Mode{} : modes[0]);
}

std::string DescribePairState(const State& x, const Mode& m) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "state x_rel = %.9g um, v_rel = %.6g m/s, theta_avg = %.9g rad, omega_avg = %.9g rad/s; mode flank "
                "%+d%s%s",
                x[0] * 1e6, x[1], x[2], x[3], static_cast<int>(m.flank), m.clipped ? " clipped" : "",
                m.floored ? " floored" : "");
  return buf;
}

}  // namespace gearilc
