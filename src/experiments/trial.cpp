#include <cmath>
#include <cstdio>

#include "gearilc/experiments/trial.hpp"

#include "gearilc/experiments/control.hpp"

namespace gearilc {

Plant MakePlant(const Config& c) { return Plant(ApplyTerms(c.gear, c.terms), c.task); }

std::unique_ptr<const HybridSystem> MakeSystem(const Config& c) {
  if (c.drivetrain.empty()) return std::make_unique<Plant>(MakePlant(c));
  DrivetrainParams p = c.drivetrain;
  for (auto& m : p.meshes) m.params = ApplyTerms(m.params, c.terms);
  if (!c.terms.speed_resistance)
    for (auto& l : p.loads)
      l.speed_linear_N_m_s_per_rad = l.speed_quadratic_N_m_s2_per_rad2 = l.speed_linear_N_s_per_rad =
          l.speed_quadratic_N_s2_per_rad2 = 0.0;
  return std::make_unique<Drivetrain>(p, c.task);
}

double RelativeChange(double a, double b) {
  const double scale = std::max(std::fabs(a), std::fabs(b));
  return scale == 0.0 ? 0.0 : std::fabs(a - b) / scale;
}

ConvergenceReport CompareMetrics(const TrialMetrics& nominal, const TrialMetrics& tight,
                                 const CheckOptions& options) {
  ConvergenceReport r;
  r.tighten_factor = options.tighten_factor;
  r.rel_threshold = options.rel_threshold;
  const auto a = MetricValues(nominal), b = MetricValues(tight);
  for (std::size_t i = 0; i < a.size(); ++i) {
    MetricCheck m{a[i].first, a[i].second, b[i].second, RelativeChange(a[i].second, b[i].second), false};
    m.converged = m.rel_change <= options.rel_threshold;
    r.all_converged = r.all_converged && m.converged;
    r.metrics.push_back(m);
  }
  return r;
}

TrialResult SimulateTightened(const HybridSystem& plant, const Config& config, const TrialInput& input) {
  const Numerics tight = config.numerics.Tightened(config.check.tighten_factor);
  try {
    return SimulateWithChannel(plant, config.sampling, tight, config.control, input);
  } catch (const SolverFailure& e) {
    char ctx[96];
    std::snprintf(ctx, sizeof ctx, "in the --check repeat (tolerances / %g)", config.check.tighten_factor);
    throw e.In(ctx);
  }
}

TrialMetrics MetricsOf(const TrialResult& result, const Config& config) {
  return ComputeMetrics(result, config.windows.Effective(config.task), config.sampling, ExcitedOrdersOf(config.gear));
}

TrialOutcome RunTrial(const Config& config, const std::string& name, bool check,
                      const TrialInput& input) {
  Validate(config);
  const auto system = MakeSystem(config);
  const HybridSystem& plant = *system;
  TrialOutcome out;
  out.name = name;
  out.result = SimulateWithChannel(plant, config.sampling, config.numerics, config.control, input);
  out.metrics = MetricsOf(out.result, config);
  if (check) {
    // the same trial at tolerances tightened by the configured factor
    const TrialResult r = SimulateTightened(plant, config, input);
    out.check = CompareMetrics(out.metrics, MetricsOf(r, config), config.check);
  }
  return out;
}

}  // namespace gearilc
