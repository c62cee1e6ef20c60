#pragma once
// The paired Monte Carlo batch of section 3.6. Case i draws its plant and task factors once
// from a stream keyed by (seed, i) alone, then runs on that sampled plant: the uncontrolled
// baseline, the full CF-ILC learning with rollback, and the rollback-disabled audit. Results
// are therefore the same whatever the number of threads and however the cases are split
// into shards; the batch statistics are computed from the case records in case order.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gearilc/experiments/learning.hpp"

namespace gearilc {

// the factor groups of section 3.6, in draw order
enum class FactorGroup : int {
  kStiffness = 0,   // k_m and every TVMS amplitude
  kSpeed,           // omega_h and omega_l
  kResistance,      // C_v and C_a
  kBacklash,        // b_half
  kDamping,         // c_m
  kLoad,            // F_static
  kTe,              // e_a
  kInertiaPinion,   // J_p
  kInertiaGear,     // J_g
  // the control groups, drawn after the noise (so the physical draws are those of 0.1)
  kGain,            // gamma_0, gamma_max
  kRetention,       // 1 - q_f
  kCutoff,          // f_c
  kBounds,          // u_min, u_max, du_max
};
inline constexpr int kNumFactorGroups = 13;
inline constexpr int kNumPhysicalGroups = 9;
const char* FactorGroupName(FactorGroup g);

// one case's draws
struct CaseDraw {
  std::array<double, kNumFactorGroups> factor{};  // f_p = max(1 + sigma_p xi, floor)
  double noise_um = 0.0;                           // DTE-feedback noise amplitude (half-normal)
};

CaseDraw DrawCase(const PerturbOptions& options, std::uint64_t seed, long case_index);
// the case's problem: the base problem with the factors applied
LearningProblem ApplyDraw(const LearningProblem& base, const CaseDraw& draw, std::uint64_t seed, long case_index);

// what one case produced
struct CaseRecord {
  long index = 0;
  CaseDraw draw;
  bool failed = false;
  std::string failure;  // the solver's report when failed
  // baseline and selected (trade-off) trial, window metrics
  struct Figures {
    double dte_ac_rms_um = 0, mesh_force_ac_rms_kN = 0, contact_loss_pct = 0;
    long reengagements = 0;
  };
  Figures baseline;
  int selected_trial = 0;  // 0: fell back to the baseline
  Figures selected;
  double dte_suppression_pct = 0, force_suppression_pct = 0;
  long rollbacks = 0;                      // rejected trials with rollback
  long unsafe_executed = 0, unsafe_retained = 0;        // with rollback
  long nr_unsafe_executed = 0, nr_unsafe_retained = 0;  // rollback disabled
  double wall_s = 0;  // not part of any statistic
  double integration_s = 0;  // of wall_s, the rollback run's trials' integration (a timing, like it)
};

// what a case's learning run leaves besides its record (e.g. its traces), given the case's
// own problem; called only for a case whose solver did not fail. The run is the observer's to
// change (RestoreRecords: a record the memory rule dropped)
using CaseObserver = std::function<void(const CaseRecord&, const LearningProblem&, LearningRun&)>;

// run one case; a solver failure is recorded in the record, not thrown
CaseRecord RunCase(const LearningProblem& base, const PerturbOptions& options, std::uint64_t seed, long case_index, const CaseObserver& observe = {});

// a distribution over the completed cases
struct Distribution {
  double mean = 0, median = 0, q1 = 0, q3 = 0, min = 0, max = 0;
};

// the section 3.6 statistics of a set of cases
struct BatchStatistics {
  long cases = 0, completed = 0, failed = 0;
  std::vector<long> failed_cases;
  Distribution dte_suppression_pct, force_suppression_pct;
  long both_positive = 0, dte_nonnegative = 0, force_nonnegative = 0;
  double selected_contact_loss_pct_median = 0, selected_reengagements_median = 0;
  std::vector<long> selected_trial_histogram;  // [j]: cases whose trade-off pick is trial j
  long rollbacks = 0, unsafe_executed = 0, unsafe_retained = 0;
  long norollback_unsafe_executed = 0, norollback_unsafe_retained = 0;
  long fallback_to_baseline = 0;
};

// over the finished cases (sorted by index)
BatchStatistics ComputeBatchStatistics(const std::vector<CaseRecord>& cases, int learning_trials);

// percentile with linear interpolation between order statistics (numpy's default)
double Percentile(std::vector<double> v, double p);

}  // namespace gearilc
