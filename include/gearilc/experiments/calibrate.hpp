#pragma once
// gearsim calibrate: fit numeric config keys to target metrics of the uncontrolled cases of
// the ablation (and to measured time series) by NLopt, a seeded global stage (CRS2) then a
// local derivative-free one (BOBYQA), in the unit cube of the parameters' bounds (log where
// asked). Every evaluation goes through a store first, so an interrupted fit replays the
// same deterministic sequence from its journal. At the optimum, the Gauss-Newton covariance
// from a finite-difference Jacobian of the residuals gives each parameter's std, the
// correlations and the identifiability warnings.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gearilc/experiments/sweep.hpp"  // ProblemMaker
#include "gearilc/metrics/metrics.hpp"

namespace gearilc {

struct CalibrationParameter {
  std::string key;  // a numeric key path of the key table
  double min = 0, max = 0;  // bounds in the file's units
  bool log = false;          // search log(value) uniformly
};

struct CalibrationTarget {
  std::string case_name = "full";  // an ablation case (AblationCases)
  // a metric of the case's trial (a per-trial key of summary.json) and its target value
  std::string metric;
  double value = 0;
  double weight = 1;
  bool relative = true;  // residual (simulated - value) / |value|; false: simulated - value
  // or a measured series: its times and values in the column's units, compared at its times
  std::string trace_file, column;
  std::vector<double> t_s, y;
  int line = 0;  // the targets file's line, for messages

  bool is_trace() const { return !column.empty(); }
  std::string Describe() const;  // "full dte_ac_rms_um = 19.39" or "full dte_um from measured.csv"
};

struct CalibrationSpec {
  std::vector<CalibrationParameter> parameters;
  std::vector<CalibrationTarget> targets;
  std::uint64_t seed = 1;
  long global_evaluations = 0;  // 0: 30 per parameter
  long local_evaluations = 0;   // 0: 60 per parameter
  double target_tolerance = 0.01;  // the residuals' assumed uncertainty (1 %): the covariance's scale
};

// one evaluated parameter vector
struct Evaluation {
  std::vector<double> x;  // in the file's units
  bool failed = false;
  std::string failure;
  std::vector<double> simulated;  // per target: its metric, or the RMS difference of a series
  std::vector<double> residuals;  // per target: sqrt(weight) x the (relative) residual
  double cost = 0;                // sum of squared residuals
};

// a journal of evaluations, keyed by the exact parameter vector
class EvaluationStore {
 public:
  virtual ~EvaluationStore() = default;
  virtual std::optional<Evaluation> Find(const std::vector<double>& x) = 0;
  virtual void Save(const Evaluation& e) = 0;
};

struct CalibrationProgress {
  long evaluations = 0, budget = 0, replayed = 0;
  double best_cost = 0, elapsed_s = 0;
  const char* stage = "";
};

struct CalibrationResult {
  Evaluation initial, best;
  std::vector<double> std;            // per parameter; +inf where the targets do not determine it
  std::vector<bool> at_bound;
  std::vector<std::vector<double>> correlation;  // NaN where a std is infinite
  std::vector<std::string> warnings;
  long evaluations = 0, replayed = 0, global_evaluations = 0, local_evaluations = 0, jacobian_evaluations = 0;
  std::vector<double> best_cost_history;  // the best cost after each evaluation of the search
  std::string global_result, local_result;  // NLopt's return codes
};

// the metrics a target may name: every per-trial metric (MetricDescriptors, metrics.hpp);
// MetricByName reads one
std::vector<std::string> MetricNames();

// the targets' cases, each one uncontrolled trial, on up to jobs threads
Evaluation Evaluate(const ProblemMaker& make, const CalibrationSpec& spec, const std::vector<double>& x, int jobs);

// the --set assignments of a parameter vector
std::vector<std::string> CalibrationOverrides(const CalibrationSpec& spec, const std::vector<double>& x);

// the fit, from x0 (the base config's values, clamped into the bounds)
CalibrationResult Calibrate(const ProblemMaker& make, const CalibrationSpec& spec, const std::vector<double>& x0,
                            int jobs, EvaluationStore* store,
                            const std::function<void(const CalibrationProgress&)>& progress = {});

}  // namespace gearilc
