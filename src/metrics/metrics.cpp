#include "gearilc/metrics/metrics.hpp"

#include "gearilc/metrics/orders.hpp"
#include "gearilc/integrate/integrator.hpp"  // SolverFailure
#include "gearilc/model/plant.hpp"          // DescribePairState

#include <algorithm>
#include <cmath>
#include <limits>

namespace gearilc {

void RequireFiniteMetrics(const TrialMetrics& m, const TrialResult& trial) {
  auto all = MetricValues(m);
  all.push_back({"impact_velocity_max_m_per_s", m.impact_velocity_max_m_per_s});
  all.push_back({"impact_velocity_mean_m_per_s", m.impact_velocity_mean_m_per_s});
  all.push_back({"impact_energy_max_J", m.impact_energy_max_J});
  const char* order_names[] = {"dte_order1_um", "dte_order2_um", "dte_order3_um"};
  const char* force_names[] = {"force_order1_kN", "force_order2_kN", "force_order3_kN"};
  for (std::size_t i = 0; i < 3; ++i) {
    all.push_back({order_names[i], m.dte_order_um[i]});
    all.push_back({force_names[i], m.force_order_kN[i]});
  }
  for (const auto& [name, v] : all) {
    if (std::isfinite(v)) continue;
    // the report: the first sample whose state is not finite (else the last one)
    const Trace& tr = trial.trace;
    std::size_t k = 0;
    while (k + 1 < tr.size() && std::isfinite(tr.x_rel_m[k]) && std::isfinite(tr.v_rel_m_per_s[k]) &&
           std::isfinite(tr.theta_avg_rad[k]) && std::isfinite(tr.omega_avg_rad_per_s[k]))
      ++k;
    State x{};
    double t = 0.0;
    if (tr.size() > 0) {
      x = {tr.x_rel_m[k], tr.v_rel_m_per_s[k], tr.theta_avg_rad[k], tr.omega_avg_rad_per_s[k]};
      t = tr.t_s[k];
    }
    throw SolverFailure(std::string("the metric ") + name + " is " + (std::isnan(v) ? "nan" : "inf") +
                            ": the trial's signals are not finite (a parameter far outside a gear's range? "
                            "see the derived quantities printed at the start)",
                        t, StateVector(x.begin(), x.end()), Modes{Mode{}}, DescribePairState(x, Mode{}));
  }
}

SampleRange SamplesBetween(double t_a, double t_b, const Sampling& sampling, long n_samples) {
  const double fs = sampling.rate_Hz;
  const double eps = 1e-9;
  SampleRange r;
  r.begin = std::max(0L, static_cast<long>(std::ceil(t_a * fs - eps)));
  r.end = std::min(n_samples - 1, static_cast<long>(std::floor(t_b * fs + eps)));
  return r;
}

double Mean(std::span<const double> s) {
  // two-pass sums in a fixed order: bit-for-bit reproducible
  double sum = 0.0;
  for (double v : s) sum += v;
  return s.empty() ? 0.0 : sum / static_cast<double>(s.size());
}

double AcRms(std::span<const double> s) {
  if (s.empty()) return 0.0;
  const double m = Mean(s);
  double sq = 0.0;
  for (double v : s) sq += (v - m) * (v - m);
  return std::sqrt(sq / static_cast<double>(s.size()));
}

double PeakToPeak(std::span<const double> s) {
  if (s.empty()) return 0.0;
  const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
  return *hi - *lo;
}

double PeakAbs(std::span<const double> s) {
  double p = 0.0;
  for (double v : s) p = std::max(p, std::fabs(v));
  return p;
}

TrialMetrics ComputeMetrics(const TrialResult& trial, const Windows& windows, const Sampling& sampling,
                            int teeth_pinion) {
  ExcitedOrders orders;
  for (int n = 1; n <= 3 && teeth_pinion > 0; ++n) orders.mesh.push_back(static_cast<double>(n * teeth_pinion));
  return ComputeMetrics(trial, windows, sampling, orders);
}

TrialMetrics ComputeMetrics(const TrialResult& trial, const Windows& windows, const Sampling& sampling,
                            const ExcitedOrders& excited) {
  const Trace& tr = trial.trace;
  const long n = static_cast<long>(tr.size());
  const SampleRange w = SamplesBetween(windows.mid_start_s, windows.mid_end_s, sampling, n);
  // DTE in um and mesh force in kN over the window
  std::vector<double> dte, force;
  dte.reserve(static_cast<std::size_t>(w.count()));
  force.reserve(static_cast<std::size_t>(w.count()));
  long lost = 0, reeng = 0;
  for (long k = w.begin; k <= w.end; ++k) {
    const auto i = static_cast<std::size_t>(k);
    dte.push_back(tr.x_rel_m[i] * 1e6);
    force.push_back(tr.F_mesh_N[i] * 1e-3);
    if (tr.I_c[i] == 0) ++lost;
    // k-1 may lie just before the window
    if (k > 0 && tr.I_c[i - 1] == 0 && tr.I_c[i] == 1) ++reeng;
  }
  TrialMetrics m;
  m.dte_ac_rms_um = AcRms(dte);
  m.mesh_force_ac_rms_kN = AcRms(force);
  m.dte_p2p_um = PeakToPeak(dte);
  m.mesh_force_p2p_kN = PeakToPeak(force);
  m.mesh_force_peak_kN = PeakAbs(force);
  m.contact_loss_pct = 100.0 * static_cast<double>(lost) / static_cast<double>(w.count());
  m.reengagements = reeng;
  const double t_a = tr.t_s[static_cast<std::size_t>(w.begin)];
  const double t_b = tr.t_s[static_cast<std::size_t>(w.end)];
  for (const auto& e : trial.events) {
    ++m.events[static_cast<int>(e.kind)];
    if (e.t_s >= t_a && e.t_s <= t_b) ++m.events_in_window[static_cast<int>(e.kind)];
    const bool impact = e.kind == EventKind::kReengagement || e.kind == EventKind::kFlankSwitch;
    if (impact && e.t_s >= t_a && e.t_s <= t_b) {
      ++m.impacts_in_window;
      m.impact_velocity_max_m_per_s = std::max(m.impact_velocity_max_m_per_s, e.approach_velocity_m_per_s);
      m.impact_velocity_mean_m_per_s += e.approach_velocity_m_per_s;
      m.impact_energy_max_J = std::max(m.impact_energy_max_J, e.impact_energy_J);
    }
  }
  if (m.impacts_in_window > 0) m.impact_velocity_mean_m_per_s /= static_cast<double>(m.impacts_in_window);
  if (excited.mesh.size() == 3) {
    // the mesh orders first, then every other excited one: left out, it would leak into them
    std::vector<double> orders = excited.mesh;
    orders.insert(orders.end(), excited.others.begin(), excited.others.end());
    std::vector<double> theta(tr.theta_avg_rad.begin() + w.begin, tr.theta_avg_rad.begin() + w.end + 1);
    const auto a = OrderAmplitudes(dte, theta, 0, dte.size() - 1, orders);
    const auto f = OrderAmplitudes(force, theta, 0, force.size() - 1, orders);
    for (std::size_t i = 0; i < 3; ++i) {
      m.dte_order_um[i] = a[i];
      m.force_order_kN[i] = f[i];
    }
  }
  RequireFiniteMetrics(m, trial);
  return m;
}

TrialResult MeshView(const TrialResult& trial, int mesh) {
  TrialResult v;
  const MeshTrace& m = trial.trace.meshes.at(static_cast<std::size_t>(mesh));
  Trace& t = v.trace;
  t.t_s = trial.trace.t_s;
  t.x_rel_m = m.x_rel_m;
  t.v_rel_m_per_s = m.v_rel_m_per_s;
  t.theta_avg_rad = m.theta_avg_rad;
  t.omega_avg_rad_per_s = m.omega_avg_rad_per_s;
  t.x_gap_m = m.x_gap_m;
  t.e_m = m.e_m;
  t.k_t_N_per_m = m.k_t_N_per_m;
  t.F_n_N = m.F_n_N;
  t.F_mesh_N = m.F_mesh_N;
  t.I_c = m.I_c;
  t.s_c = m.s_c;
  for (const Event& e : trial.events)
    if (e.mesh == mesh || e.kind == EventKind::kStageSwitch) v.events.push_back(e);
  v.stats = trial.stats;
  return v;
}

ShaftMetrics ShaftMetricsOf(const std::string& name, const std::vector<double>& torque, const SampleRange& w) {
  ShaftMetrics s;
  s.name = name;
  if (torque.empty() || w.count() <= 0) return s;
  const std::span<const double> win(torque.data() + w.begin, static_cast<std::size_t>(w.count()));
  s.torque_mean_N_m = Mean(win);
  s.torque_ac_rms_N_m = AcRms(win);
  s.torque_peak_N_m = PeakAbs(win);
  return s;
}

const std::vector<MetricDescriptor>& MetricDescriptors() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  static const std::vector<MetricDescriptor> table = {
      {"dte_ac_rms_um", "um", "an RMS", kInf, [](const TrialMetrics& m) { return m.dte_ac_rms_um; }},
      {"mesh_force_ac_rms_kN", "kN", "an RMS", kInf, [](const TrialMetrics& m) { return m.mesh_force_ac_rms_kN; }},
      {"dte_p2p_um", "um", "a peak-to-peak", kInf, [](const TrialMetrics& m) { return m.dte_p2p_um; }},
      {"mesh_force_p2p_kN", "kN", "a peak-to-peak", kInf, [](const TrialMetrics& m) { return m.mesh_force_p2p_kN; }},
      {"mesh_force_peak_kN", "kN", "a peak of |F_mesh|", kInf, [](const TrialMetrics& m) { return m.mesh_force_peak_kN; }},
      {"contact_loss_pct", "%", "a percentage of the window", 100.0,
       [](const TrialMetrics& m) { return m.contact_loss_pct; }},
      {"reengagements", "1", "a count", kInf, [](const TrialMetrics& m) { return static_cast<double>(m.reengagements); }},
      {"impacts_in_window", "1", "a count", kInf,
       [](const TrialMetrics& m) { return static_cast<double>(m.impacts_in_window); }},
      {"impact_velocity_max_m_per_s", "m/s", "an approach speed (the largest, 0 without impacts)", kInf,
       [](const TrialMetrics& m) { return m.impact_velocity_max_m_per_s; }},
      {"impact_velocity_mean_m_per_s", "m/s", "an approach speed (the mean, 0 without impacts)", kInf,
       [](const TrialMetrics& m) { return m.impact_velocity_mean_m_per_s; }},
      {"impact_energy_max_J", "J", "an impact energy, m v^2 / 2", kInf,
       [](const TrialMetrics& m) { return m.impact_energy_max_J; }},
      {"dte_order_1_um", "um", "an order amplitude", kInf, [](const TrialMetrics& m) { return m.dte_order_um[0]; }},
      {"dte_order_2_um", "um", "an order amplitude", kInf, [](const TrialMetrics& m) { return m.dte_order_um[1]; }},
      {"dte_order_3_um", "um", "an order amplitude", kInf, [](const TrialMetrics& m) { return m.dte_order_um[2]; }},
      {"force_order_1_kN", "kN", "an order amplitude", kInf, [](const TrialMetrics& m) { return m.force_order_kN[0]; }},
      {"force_order_2_kN", "kN", "an order amplitude", kInf, [](const TrialMetrics& m) { return m.force_order_kN[1]; }},
      {"force_order_3_kN", "kN", "an order amplitude", kInf, [](const TrialMetrics& m) { return m.force_order_kN[2]; }},
  };
  return table;
}

const MetricDescriptor* FindMetric(std::string_view name) {
  for (const auto& d : MetricDescriptors())
    if (name == d.name) return &d;
  return nullptr;
}

std::optional<double> MetricByName(const TrialMetrics& m, const std::string& n) {
  // "<mesh>.<metric>": a drivetrain mesh's (a set's mesh names have dots: ps1.sun_planet1)
  if (const auto dot = n.rfind('.'); dot != std::string::npos) {
    for (const auto& mm : m.meshes)
      if (mm.name == n.substr(0, dot)) return MetricByName(mm.metrics, n.substr(dot + 1));
    return std::nullopt;
  }
  const MetricDescriptor* d = FindMetric(n);
  if (!d) return std::nullopt;
  return d->get(m);
}

std::vector<std::pair<const char*, double>> MetricValues(const TrialMetrics& m) {
  return {{"dte_ac_rms_um", m.dte_ac_rms_um},
          {"mesh_force_ac_rms_kN", m.mesh_force_ac_rms_kN},
          {"dte_p2p_um", m.dte_p2p_um},
          {"mesh_force_p2p_kN", m.mesh_force_p2p_kN},
          {"mesh_force_peak_kN", m.mesh_force_peak_kN},
          {"contact_loss_pct", m.contact_loss_pct},
          {"reengagements", static_cast<double>(m.reengagements)}};
}

}  // namespace gearilc
