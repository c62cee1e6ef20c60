#pragma once
// An executed trial: the plant a problem describes, one trial on it with an optional
// convergence check at tightened tolerances, and what was measured. Experiments return
// plain data; src/io formats it and computes nothing.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gearilc/experiments/problem.hpp"
#include "gearilc/integrate/integrator.hpp"
#include "gearilc/metrics/metrics.hpp"
#include "gearilc/model/plant.hpp"

namespace gearilc {

// the model a problem describes, with its switched-off terms applied: the paper's pair, or
// its drivetrain
std::unique_ptr<const HybridSystem> MakeSystem(const TrialProblem& problem);
// the paper's pair of a problem (its gear, task and terms)
Plant MakePlant(const TrialProblem& problem);
// the drivetrain a problem describes, its switched-off terms applied: its drivetrain section,
// or the paper's pair as two bodies (pinion, gear), one mesh and its load on the line of action
DrivetrainParams DrivetrainOf(const TrialProblem& problem);

// one metric repeated at tightened tolerances
struct MetricCheck {
  std::string name;
  double value = 0, tight_value = 0, rel_change = 0;
  bool converged = false;
};
struct ConvergenceReport {
  double tighten_factor = 10, rel_threshold = 0;
  std::vector<MetricCheck> metrics;
  bool all_converged = true;
};
// relative change |a - b| / max(|a|, |b|), zero when both are zero
double RelativeChange(double a, double b);
ConvergenceReport CompareMetrics(const TrialMetrics& nominal, const TrialMetrics& tight,
                                 const CheckOptions& options);

// a trial's metrics under its problem: the effective windows, every excited order in the fit
TrialMetrics MetricsOf(const TrialResult& result, const TrialProblem& problem);

// an executed trial and what was measured on it
struct TrialOutcome {
  std::string name;
  TrialResult result;
  TrialMetrics metrics;
  std::optional<ConvergenceReport> check;  // set with --check
};

// the same trial at the tolerances of --check (numerics tightened by check.tighten_factor);
// a solver failure there says so
TrialResult SimulateTightened(const HybridSystem& plant, const TrialProblem& problem, const TrialInput& input);

// one uncontrolled trial of the problem (u = 0 unless input is given); throws SolverFailure
TrialOutcome RunTrial(const TrialProblem& problem, const std::string& name, bool check,
                      const TrialInput& input = {});

}  // namespace gearilc
