#pragma once
// Everything computed from a trial's record: window indices, AC RMS (Eq. 21, population
// standard deviation), peak-to-peak, contact loss and re-engagements on the grid, and the
// located events counted by kind.

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gearilc/integrate/trace.hpp"
#include "gearilc/metrics/orders.hpp"
#include "gearilc/model/params.hpp"

namespace gearilc {

// an inclusive range of grid samples
struct SampleRange {
  long begin = 0, end = 0;  // begin <= k <= end
  long count() const { return end - begin + 1; }
};

// grid samples with t_a <= t <= t_b (a small tolerance absorbs round-off in k / fs)
SampleRange SamplesBetween(double t_a, double t_b, const Sampling& sampling, long n_samples);

double Mean(std::span<const double> s);
double AcRms(std::span<const double> s);      // Eq. 21
double PeakToPeak(std::span<const double> s);  // max - min
double PeakAbs(std::span<const double> s);

struct MeshMetrics;
// a shaft's twist torque in the mid window
struct ShaftMetrics {
  std::string name;
  double torque_mean_N_m = 0, torque_ac_rms_N_m = 0, torque_peak_N_m = 0;  // peak: max |T|
};

// the per-trial figures reported in the summary
struct TrialMetrics {
  double dte_ac_rms_um = 0, mesh_force_ac_rms_kN = 0;
  double dte_p2p_um = 0, mesh_force_p2p_kN = 0;
  double mesh_force_peak_kN = 0;  // max |F_mesh| in the mid window
  double contact_loss_pct = 0;    // 100 * (window samples with I_c = 0) / window samples
  long reengagements = 0;         // window samples with I_c[k-1] = 0, I_c[k] = 1
  std::array<long, kNumEventKinds> events{};            // located events, whole trial
  std::array<long, kNumEventKinds> events_in_window{};  // located events in the mid window
  // impact severity over the located re-engagements and flank switches in the mid window
  // (0 when there are none; impacts_in_window says how many)
  long impacts_in_window = 0;
  double impact_velocity_max_m_per_s = 0, impact_velocity_mean_m_per_s = 0;
  double impact_energy_max_J = 0;
  // amplitudes of mesh orders 1, 2, 3 (Z_p, 2 Z_p, 3 Z_p of the pinion) of DTE and mesh
  // force in the mid window, fitted on the phase theta_avg (orders.hpp); 0 without teeth
  std::array<double, 3> dte_order_um{}, force_order_kN{};
  // a drivetrain: every mesh's figures in config order (the flat ones are the controlled
  // mesh's) and every shaft's torque; empty for the paper's pair
  std::vector<MeshMetrics> meshes;
  std::vector<ShaftMetrics> shafts;
  // a planetary structure: per carrier, the largest planet's mean sun-planet mesh force over
  // the planets' mean (mid window, magnitudes); 1 is equal sharing
  std::vector<std::pair<std::string, double>> load_sharing;
};
struct MeshMetrics {
  std::string name;
  TrialMetrics metrics;
};

// one mesh of a drivetrain's trial as a trial of its own: its signals in the flat columns,
// its events alone (stage switches kept)
TrialResult MeshView(const TrialResult& trial, int mesh);
ShaftMetrics ShaftMetricsOf(const std::string& name, const std::vector<double>& torque_N_m, const SampleRange& window);

// orders: the excited orders (metrics/orders.hpp), all fitted together, the mesh ones
// reported (none: no order amplitudes). A metric that is not finite throws SolverFailure
// naming it (with the first sample whose state is not finite): a NaN is never a result
TrialMetrics ComputeMetrics(const TrialResult& trial, const Windows& windows, const Sampling& sampling,
                            const ExcitedOrders& orders);
// teeth_pinion: Z_p for the mesh-order amplitudes, fitted alone (0: none)
TrialMetrics ComputeMetrics(const TrialResult& trial, const Windows& windows,
                            const Sampling& sampling, int teeth_pinion = 0);

// every per-trial metric, once: its name in summary.json (and in calibrate's targets, sweep's
// columns and --check), its unit, what it is by nature (a bound on its value: none is
// negative, a percentage is at most 100) and how it is read; a drivetrain mesh's is
// "<mesh>.<name>"
struct MetricDescriptor {
  const char* name;
  const char* unit;
  const char* nature;  // "an RMS", for messages
  double max;          // infinity, or 100 for a percentage
  double (*get)(const TrialMetrics&);
};
const std::vector<MetricDescriptor>& MetricDescriptors();
// the descriptor of a bare name, or nullptr
const MetricDescriptor* FindMetric(std::string_view name);
// a metric of m by name, "<mesh>.<name>" for a drivetrain mesh's; nullopt when there is none
std::optional<double> MetricByName(const TrialMetrics& m, const std::string& name);

// the metrics as (name, value) pairs in report order: what --check compares
std::vector<std::pair<const char*, double>> MetricValues(const TrialMetrics& m);

// throws SolverFailure when any figure of m is NaN or infinite (ComputeMetrics calls it)
void RequireFiniteMetrics(const TrialMetrics& m, const TrialResult& trial);

}  // namespace gearilc
