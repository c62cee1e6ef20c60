#include "gearilc/model/params.hpp"

#include <cmath>
#include <limits>
#include <utility>

namespace gearilc {

namespace {
constexpr double kPi = 3.141592653589793;
}  // namespace

// gear: the loaded flank needs a load (the ranges of the members are in the key table)
std::optional<Invalid> GearParams::Check() const {
  if (static_load_N == 0.0)
    return Invalid{"load.static_N", "must be non-zero (it sets the loaded flank)"};
  return std::nullopt;
}

double Task::StageAcceleration(int stage) const {
  if (stage == 0) return high_speed_rad_per_s / accel_end_s;
  if (stage == 1) return (low_speed_rad_per_s - high_speed_rad_per_s) / (brake_end_s - accel_end_s);
  return 0.0;
}

double Task::SpeedAt(double t) const {
  if (t < accel_end_s) return StageAcceleration(0) * t;
  if (t < brake_end_s) return high_speed_rad_per_s + StageAcceleration(1) * (t - accel_end_s);
  return low_speed_rad_per_s;
}

double Task::AngleAt(double t) const {
  const double a0 = StageAcceleration(0), a1 = StageAcceleration(1);
  if (t < accel_end_s) return 0.5 * a0 * t * t;
  const double th1 = 0.5 * a0 * accel_end_s * accel_end_s;
  if (t < brake_end_s) {
    const double d = t - accel_end_s;
    return th1 + high_speed_rad_per_s * d + 0.5 * a1 * d * d;
  }
  const double d1 = brake_end_s - accel_end_s;
  const double th2 = th1 + high_speed_rad_per_s * d1 + 0.5 * a1 * d1 * d1;
  return th2 + low_speed_rad_per_s * (t - brake_end_s);
}

std::optional<Invalid> Task::Check() const {
  if (!(brake_end_s > accel_end_s)) return Invalid{"task.brake_end_s", "must exceed task.accel_end_s"};
  if (!(brake_end_s <= horizon_s)) return Invalid{"task.brake_end_s", "must not exceed task.horizon_s"};
  return std::nullopt;
}

// sampling: the horizon must be a whole number of samples
std::optional<Invalid> Sampling::Check(const Task& task) const {
  // memory: every trace holds 15 signals per sample, and a learning run keeps one per trial
  const double samples = SamplesOf(task);
  if (samples > kMaxSamples)
    return Invalid{"sampling.rate_Hz", "the grid would hold " + std::to_string(static_cast<long long>(samples)) +
                                           " samples (T x fs + 1); at most " +
                                           std::to_string(static_cast<long long>(kMaxSamples)) +
                                           " fit the memory a trial may take"};
  const double n = task.horizon_s * rate_Hz;
  if (std::fabs(n - std::round(n)) > 1e-9 * std::max(1.0, n))
    return Invalid{"task.horizon_s", "the horizon (" + std::to_string(task.horizon_s) +
                                         " s) is not a whole number of samples at " +
                                         std::to_string(rate_Hz) + " Hz"};
  const std::pair<const char*, double> switches[] = {{"task.accel_end_s", task.accel_end_s},
                                                      {"task.brake_end_s", task.brake_end_s}};
  for (const auto& [key, t] : switches) {
    const double k = t * rate_Hz;
    if (std::fabs(k - std::round(k)) > 1e-9 * std::max(1.0, k))
      return Invalid{key, "stage switch times must fall on the sampling grid"};
  }
  return std::nullopt;
}

std::optional<Invalid> Windows::Check(const Task& task) const {
  if (!(mid_start_s >= 0.0 && mid_start_s <= task.horizon_s))
    return Invalid{"windows.mid_start_s", "the window lies outside the horizon [0, " +
                                              std::to_string(task.horizon_s) + "] s"};
  if (!(mid_end_s > mid_start_s)) return Invalid{"windows.mid_end_s", "must exceed windows.mid_start_s"};
  if (!(mid_end_s <= task.horizon_s))
    return Invalid{"windows.mid_end_s", "the window lies outside the horizon [0, " +
                                            std::to_string(task.horizon_s) + "] s"};
  if (!(steady_start_s >= 0.0 && steady_start_s < task.horizon_s))
    return Invalid{"windows.steady_start_s", "the window lies outside the horizon [0, " +
                                                 std::to_string(task.horizon_s) + ") s"};
  return std::nullopt;
  return std::nullopt;
}

std::optional<Invalid> Windows::Check(const Task& task, const Sampling& sampling) const {
  if (auto bad = Check(task)) return bad;
  // a window without samples has no mean, so its metrics would be NaN
  const double mid = sampling.SamplesBetween(mid_start_s, mid_end_s);
  if (mid < 2.0)
    return Invalid{"windows.mid_end_s", "the mid window holds " + std::to_string(static_cast<long>(mid)) +
                                            " samples at sampling.rate_Hz; it needs at least 2"};
  const double steady = sampling.SamplesBetween(steady_start_s, task.horizon_s);
  if (steady < 3.0)
    return Invalid{"windows.steady_start_s", "the steady window holds " + std::to_string(static_cast<long>(steady)) +
                                                 " samples at sampling.rate_Hz; it needs at least 3 (a second difference)"};
  return std::nullopt;
}


Numerics Numerics::Tightened(double factor) const {
  Numerics n = *this;
  n.rtol /= factor;
  n.atol_x_m /= factor;
  n.atol_v_m_per_s /= factor;
  n.atol_theta_rad /= factor;
  n.atol_omega_rad_per_s /= factor;
  n.rk4_step_s /= factor;
  n.event_time_tol_s /= factor;
  // smaller steps need a larger budget, or the repeat fails for want of steps
  n.max_steps = static_cast<long>(std::ceil(static_cast<double>(n.max_steps) * factor));
  return n;
}

std::optional<Invalid> Numerics::Check(const Sampling& sampling) const {
  // checked whichever integrator is selected: --check and the tests switch to RK4
  if (!(rk4_step_s > 0.0)) return Invalid{"numerics.rk4_step_s", "must be positive"};
  const double sub = sampling.period_s() / rk4_step_s;
  if (std::fabs(sub - std::round(sub)) > 1e-6 * sub)
    return Invalid{"numerics.rk4_step_s", "must divide the sampling period exactly"};
  return std::nullopt;
}

// switched-off terms become plain zeros, so the plant has one code path
GearParams ApplyTerms(const GearParams& gear, const ModelTerms& terms) {
  GearParams g = gear;
  if (!terms.tvms) g.harmonics.clear();
  if (!terms.stiffness_floor) g.stiffness_floor_ratio = -std::numeric_limits<double>::infinity();
  if (!terms.transmission_error) g.te_amplitude_m = 0.0;
  if (!terms.backlash) g.half_backlash_m = 0.0;
  if (!terms.contact_damping) g.contact_damping_N_s_per_m = 0.0;
  if (!terms.speed_resistance) {
    g.speed_linear_N_s_per_rad = 0.0;
    g.speed_quadratic_N_s2_per_rad2 = 0.0;
  }
  return g;
}

Derived ComputeDerived(const GearParams& g) {
  Derived d;
  d.base_radius_pinion_m = g.module_m * g.teeth_pinion / 2.0 * std::cos(g.pressure_angle_rad);
  d.base_radius_gear_m = g.module_m * g.teeth_gear / 2.0 * std::cos(g.pressure_angle_rad);
  const double rp = d.base_radius_pinion_m, rg = d.base_radius_gear_m;
  const double Jp = g.inertia_pinion_kg_m2, Jg = g.inertia_gear_kg_m2;
  d.equivalent_mass_kg = Jp * Jg / (Jp * rg * rg + Jg * rp * rp);
  const double k = g.mesh_stiffness_N_per_m, m = d.equivalent_mass_kg;
  d.natural_frequency_Hz = std::sqrt(k / m) / (2.0 * kPi);
  d.damping_ratio = g.contact_damping_N_s_per_m / (2.0 * std::sqrt(k * m));
  const double sgn = g.static_load_N > 0 ? 1.0 : -1.0;
  d.x_bias_m = sgn * (g.half_backlash_m + std::fabs(g.static_load_N) / k);
  d.G_yu_kN_per_um = k * 1e-6 / 1000.0;
  return d;
}

}  // namespace gearilc
