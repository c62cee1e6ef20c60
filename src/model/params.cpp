#include "gearilc/model/params.hpp"

#include "gearilc/model/mesh_stiffness.hpp"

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

std::vector<TaskSegment> Task::Segments() const {
  std::vector<TaskSegment> s;
  switch (profile) {
    case SpeedProfile::kThreeStage: {
      // the same expressions as Eq. 15 written stage by stage, so the paper's task keeps its bits
      const double a0 = StageAcceleration(0), a1 = StageAcceleration(1);
      const double th1 = 0.5 * a0 * accel_end_s * accel_end_s;
      const double d1 = brake_end_s - accel_end_s;
      const double th2 = th1 + high_speed_rad_per_s * d1 + 0.5 * a1 * d1 * d1;
      s = {{0.0, 0.0, 0.0, a0}, {accel_end_s, high_speed_rad_per_s, th1, a1}, {brake_end_s, low_speed_rad_per_s, th2, 0.0}};
      break;
    }
    case SpeedProfile::kConstant: s = {{0.0, speed_rad_per_s, 0.0, 0.0}}; break;
    case SpeedProfile::kTable: {
      double angle = 0.0;
      for (std::size_t i = 0; i < table.size(); ++i) {
        const auto& p = table[i];
        double a = 0.0;
        if (i + 1 < table.size()) a = (table[i + 1].speed_rad_per_s - p.speed_rad_per_s) / (table[i + 1].t_s - p.t_s);
        s.push_back({p.t_s, p.speed_rad_per_s, angle, a});
        if (i + 1 < table.size()) {
          const double d = table[i + 1].t_s - p.t_s;
          angle = angle + p.speed_rad_per_s * d + 0.5 * a * d * d;
        }
      }
      break;
    }
  }
  // pieces that start at or after the horizon never run
  while (s.size() > 1 && s.back().t_begin_s >= horizon_s) s.pop_back();
  return s;
}

std::size_t Task::SegmentAt(const std::vector<TaskSegment>& segments, double t) {
  std::size_t i = 0;
  while (i + 1 < segments.size() && segments[i + 1].t_begin_s <= t) ++i;
  return i;
}

double Task::SpeedAt(double t) const {
  const auto s = Segments();
  const auto& p = s[SegmentAt(s, t)];
  return p.speed0_rad_per_s + p.accel_rad_per_s2 * (t - p.t_begin_s);
}

double Task::AngleAt(double t) const {
  const auto s = Segments();
  const auto& p = s[SegmentAt(s, t)];
  const double d = t - p.t_begin_s;
  return p.angle0_rad + p.speed0_rad_per_s * d + 0.5 * p.accel_rad_per_s2 * d * d;
}

void Task::ScaleSpeeds(double f) {
  high_speed_rad_per_s *= f;  // same three-stage structure
  low_speed_rad_per_s *= f;
  speed_rad_per_s *= f;
  for (auto& p : table) p.speed_rad_per_s *= f;
}

std::optional<TableProblem> Task::CheckTable(const std::vector<SpeedPoint>& table, double horizon_s) {
  if (table.size() < 2) return TableProblem{0, 0, "a speed profile needs at least two rows (from t_s = 0 to the horizon)"};
  if (table[0].t_s != 0.0) return TableProblem{0, 0, "the profile must start at t_s = 0"};
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (!std::isfinite(table[i].speed_rad_per_s)) return TableProblem{i, 1, "the speed must be finite"};
    if (i > 0 && !(table[i].t_s > table[i - 1].t_s))
      return TableProblem{i, 0, "t_s must increase strictly from row to row"};
  }
  if (table.back().t_s < horizon_s)
    return TableProblem{table.size() - 1, 0,
                        "the profile ends at " + std::to_string(table.back().t_s) + " s, before task.horizon_s (" +
                            std::to_string(horizon_s) + " s)"};
  return std::nullopt;
}

std::optional<Invalid> Task::Check() const {
  switch (profile) {
    case SpeedProfile::kThreeStage:
      if (!(brake_end_s > accel_end_s)) return Invalid{"task.brake_end_s", "must exceed task.accel_end_s"};
      if (!(brake_end_s <= horizon_s)) return Invalid{"task.brake_end_s", "must not exceed task.horizon_s"};
      break;
    case SpeedProfile::kConstant: break;
    case SpeedProfile::kTable:
      if (auto bad = CheckTable(table, horizon_s))
        return Invalid{"task.table_file", "row " + std::to_string(bad->row + 1) + ": " + bad->message};
      break;
  }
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
    if (task.profile != SpeedProfile::kThreeStage) break;  // a table's breakpoints may fall anywhere
    const double k = t * rate_Hz;
    if (std::fabs(k - std::round(k)) > 1e-9 * std::max(1.0, k))
      return Invalid{key, "stage switch times must fall on the sampling grid"};
  }
  return std::nullopt;
}

std::optional<Invalid> Windows::Check(const Task& task) const {
  // a round-off's slack at the horizon: a window shifted by the settle time (0.2 + 0.1 s)
  // may end a bit past 0.3 s
  const double T = task.horizon_s * (1.0 + 1e-12);
  char mid[96], horizon[48];
  std::snprintf(mid, sizeof mid, "the mid window [%g, %g] s", mid_start_s, mid_end_s);
  std::snprintf(horizon, sizeof horizon, "the horizon %g s", task.horizon_s);
  if (!(mid_start_s >= 0.0 && mid_start_s <= T))
    return Invalid{"windows.mid_start_s", std::string(mid) + " starts past " + horizon};
  if (!(mid_end_s > mid_start_s)) return Invalid{"windows.mid_end_s", "must exceed windows.mid_start_s"};
  if (!(mid_end_s <= T)) return Invalid{"windows.mid_end_s", std::string(mid) + " ends past " + horizon};
  if (!(steady_start_s >= 0.0 && steady_start_s < task.horizon_s)) {
    char steady[64];
    std::snprintf(steady, sizeof steady, "the steady window starts at %g s, not before ", steady_start_s);
    return Invalid{"windows.steady_start_s", std::string(steady) + horizon};
  }
  return std::nullopt;
}

std::optional<Invalid> Windows::Check(const Task& task, const Sampling& sampling) const {
  if (auto bad = Effective(task).Check(task)) {
    if (task.profile == SpeedProfile::kConstant && task.settle_s > 0.0) {
      char note[80];
      std::snprintf(note, sizeof note, " (the windows start task.settle_s = %g s later)", task.settle_s);
      bad->message += note;
    }
    return bad;
  }
  const Windows w = Effective(task);
  const double mid_start_s = w.mid_start_s, mid_end_s = w.mid_end_s, steady_start_s = w.steady_start_s;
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
  n.atol_twist_rad /= factor;
  n.atol_twist_rate_rad_per_s /= factor;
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
  // a table or ISO 6336 sets k_m to its period mean: the floor, x_bias and G_yu follow it
  g.mesh_stiffness_N_per_m = ModelMeanStiffness(g);
  if (!terms.tvms) {
    g.stiffness_model = StiffnessModel::kHarmonics;  // k_raw = k_m
    g.harmonics.clear();
  }
  if (!terms.stiffness_floor) g.stiffness_floor_ratio = -std::numeric_limits<double>::infinity();
  if (!terms.transmission_error) {
    g.te_amplitude_m = 0.0;
    g.te_harmonics.clear();
    g.te_long_period.clear();
    g.te_table.clear();
  }
  if (!terms.backlash) g.half_backlash_m = 0.0;
  if (!terms.contact_damping) g.contact_damping_N_s_per_m = 0.0;
  if (!terms.speed_resistance) {
    g.speed_linear_N_s_per_rad = 0.0;
    g.speed_quadratic_N_s2_per_rad2 = 0.0;
  }
  return g;
}

ModelTerms BothTerms(const ModelTerms& a, const ModelTerms& b) {
  return {a.tvms && b.tvms,
          a.stiffness_floor && b.stiffness_floor,
          a.transmission_error && b.transmission_error,
          a.backlash && b.backlash,
          a.contact_damping && b.contact_damping,
          a.speed_resistance && b.speed_resistance};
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
