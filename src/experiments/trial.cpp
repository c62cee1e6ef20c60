#include <cmath>

#include "gearilc/experiments/trial.hpp"

namespace gearilc {

Plant MakePlant(const Config& c) { return Plant(ApplyTerms(c.gear, c.terms), c.task); }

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

TrialOutcome RunTrial(const Config& config, const std::string& name, bool check,
                      const TrialInput& input) {
  const Plant plant = MakePlant(config);
  TrialOutcome out;
  out.name = name;
  out.result = SimulateTrial(plant, config.sampling, config.numerics, input);
  out.metrics = ComputeMetrics(out.result, config.windows, config.sampling);
  if (check) {
    // the same trial at tolerances tightened by the configured factor
    const Numerics tight = config.numerics.Tightened(config.check.tighten_factor);
    const TrialResult r = SimulateTrial(plant, config.sampling, tight, input);
    out.check = CompareMetrics(out.metrics, ComputeMetrics(r, config.windows, config.sampling),
                               config.check);
  }
  return out;
}

const std::vector<AblationCase>& AblationCases() {
  // paper values: Table 2; reference: the conventions page's independent implementation
  static const std::vector<AblationCase> cases = {
      {"full", "Full model, no control", [](Config*) {}, {19.42, 1.437, 3.28, 31},
       "19.66 / 1.555 / 3.10 / 30", false},
      {"no_backlash", "No backlash", [](Config* c) { c->terms.backlash = false; },
       {19.58, 1.586, 0, 0}, "19.65 / 1.586 / 0 / 0", false},
      {"no_contact_nonlinearity", "No contact nonlinearity",
       [](Config* c) {
         c->terms.backlash = false;
         c->gear.contact_law = "linear";
       },
       {19.58, 1.586, 0, 0}, "19.65 / 1.584 / 0 / 0", false},
      {"no_tvms", "No TVMS", [](Config* c) { c->terms.tvms = false; }, {18.78, 1.176, 0, 0},
       "18.76 / 1.174 / 0 / 0", false},
      {"no_contact_damping", "No contact damping", [](Config* c) { c->terms.contact_damping = false; },
       {21.24, 2.066, 12.33, 77}, "~22.4 / ~2.30 / ~12.2-12.6 / ~58-61", true},
      {"no_speed_resistance", "No speed-dependent resistance",
       [](Config* c) { c->terms.speed_resistance = false; }, {19.39, 1.388, 7.22, 55},
       "19.53 / 1.403 / 7.25 / 44", false},
      {"combined_removal", "Combined removal",
       [](Config* c) {
         c->terms.contact_damping = false;
         c->terms.speed_resistance = false;
       },
       {119.89, 6.958, 40.48, 104}, "85-107 chaotic / 4-6.3 / 48-51 / 71-81", true},
  };
  return cases;
}

std::vector<TrialOutcome> RunAblation(const Config& config, bool check) {
  std::vector<TrialOutcome> out;
  for (const auto& c : AblationCases()) {
    Config cfg = config;
    c.apply(&cfg);
    out.push_back(RunTrial(cfg, c.key, check));
  }
  return out;
}

}  // namespace gearilc
