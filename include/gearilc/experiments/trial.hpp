#pragma once
// Experiments compose the plant, the integrators and the metrics: an uncontrolled trial
// with an optional convergence check, and the Table 2 ablation. They return plain data;
// src/io formats it and computes nothing.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gearilc/config/config.hpp"
#include "gearilc/integrate/integrator.hpp"
#include "gearilc/metrics/metrics.hpp"

namespace gearilc {

// the plant a config describes, with its switched-off terms applied
Plant MakePlant(const Config& config);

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

// an executed trial and what was measured on it
struct TrialOutcome {
  std::string name;
  TrialResult result;
  TrialMetrics metrics;
  std::optional<ConvergenceReport> check;  // set with --check
};

// one uncontrolled trial of config (u = 0 unless input is given); throws SolverFailure
TrialOutcome RunTrial(const Config& config, const std::string& name, bool check,
                      const TrialInput& input = {});

// Table 2: the ablation cases, the config change each makes, and the published figures
struct AblationCase {
  std::string key;    // summary key, e.g. "no_tvms"
  std::string label;  // table label
  std::function<void(Config*)> apply;
  // paper (Table 2) and conventions-page reference values, in the order
  // DTE AC RMS um, F_mesh AC RMS kN, contact loss %, re-engagements
  std::array<double, 4> paper;
  std::string reference;  // the conventions page's figures, as printed there
  bool vibro_impact;      // undamped rows: only the regime is meaningful
};
const std::vector<AblationCase>& AblationCases();
std::vector<TrialOutcome> RunAblation(const Config& config, bool check);

}  // namespace gearilc
