#include "gearilc/io/io.hpp"
#include "gearilc/version.hpp"

namespace gearilc::io {

Json MetricsJson(const TrialMetrics& m) {
  Json j;
  for (const auto& [name, value] : MetricValues(m)) j[name] = value;
  j["reengagements"] = m.reengagements;
  Json ev, evw;
  for (int k = 0; k < kNumEventKinds; ++k) {
    const char* name = EventKindName(static_cast<EventKind>(k));
    ev[name] = m.events[static_cast<std::size_t>(k)];
    evw[name] = m.events_in_window[static_cast<std::size_t>(k)];
  }
  j["events"] = ev;
  j["events_in_window"] = evw;
  return j;
}

Json StatsJson(const SolverStats& s) {
  return Json{{"steps", s.steps},           {"rhs_evals", s.rhs_evals},
              {"witness_evals", s.witness_evals}, {"root_returns", s.root_returns},
              {"reinits", s.reinits},       {"wall_s", s.wall_s}};
}

Json CheckJson(const ConvergenceReport& r) {
  Json j{{"tighten_factor", r.tighten_factor}, {"rel_threshold", r.rel_threshold},
         {"all_converged", r.all_converged}};
  Json m;
  for (const auto& c : r.metrics)
    m[c.name] = Json{{"value", c.value}, {"tight_value", c.tight_value},
                     {"rel_change", c.rel_change}, {"converged", c.converged}};
  j["metrics"] = m;
  return j;
}

Json TrialJson(const TrialOutcome& t) {
  Json j{{"name", t.name}};
  j.update(MetricsJson(t.metrics));
  j["solver"] = StatsJson(t.result.stats);
  if (t.check) j["check"] = CheckJson(*t.check);
  return j;
}

Json DerivedJson(const Derived& d) {
  return Json{{"r_p_mm", d.base_radius_pinion_m * 1e3},
              {"r_g_mm", d.base_radius_gear_m * 1e3},
              {"m_eq_kg", d.equivalent_mass_kg},
              {"natural_frequency_Hz", d.natural_frequency_Hz},
              {"damping_ratio", d.damping_ratio},
              {"x_bias_um", d.x_bias_m * 1e6},
              {"G_yu_kN_per_um", d.G_yu_kN_per_um}};
}

Json SummaryHeader(const Config& config, const std::string& command) {
  return Json{{"gearsim_version", kVersion},
              {"command", command},
              {"config_source", config.source},
              {"config_hash", ConfigHash(config)},
              {"overrides", config.overrides},
              {"derived", DerivedJson(ComputeDerived(ApplyTerms(config.gear, config.terms)))}};
}

}  // namespace gearilc::io
