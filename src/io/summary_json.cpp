#include "gearilc/io/summary_json.hpp"

#include "gearilc/config/key_table.hpp"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <sstream>

#include "gearilc/experiments/ablate.hpp"
#include "gearilc/io/reference.hpp"
#include "gearilc/git_commit.hpp"
#include "gearilc/version.hpp"

namespace gearilc::io {

namespace {

std::string UtcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// a varied trial's task: its speed levels and stage times
Json TaskJson(const Task& k) {
  auto rpm = [](double rad_per_s) { return config::ToFile(config::Conversion::kRpm, rad_per_s); };
  if (k.profile == SpeedProfile::kConstant) return Json{{"speed_rpm", rpm(k.speed_rad_per_s)}};
  return Json{{"high_speed_rpm", rpm(k.high_speed_rad_per_s)}, {"low_speed_rpm", rpm(k.low_speed_rad_per_s)},
              {"accel_end_s", k.accel_end_s}, {"brake_end_s", k.brake_end_s}};
}

// a learning trial j >= 1 as the run summary lists it
Json LearningTrialJson(const LearningTrial& t) {
  Json j{{"name", "trial_" + std::to_string(t.trial)}, {"trial", t.trial}};
  j.update(MetricsJson(t.metrics));
  j["gamma"] = t.decision.gamma_used;
  j["gamma_next"] = t.decision.gamma_next;
  j["retained"] = t.decision.retained;
  j["accepted"] = t.decision.retained;  // the 0.1 name of "retained", kept for readers of it
  j["safe"] = t.decision.safe;
  j["failed_limits"] = t.decision.failed;
  j["input_peak_kN"] = t.input_peak_kN;
  j["input_max_step_kN"] = t.input_max_step_kN;
  j.update(ScoresJson(t.scores));
  j["solver"] = StatsJson(t.stats);
  if (t.check) j["check"] = CheckJson(*t.check);
  if (t.task) j["task"] = TaskJson(*t.task);  // a varied task: the trial's own
  if (t.uncontrolled) {
    const TrialMetrics& u = *t.uncontrolled;
    j["uncontrolled"] = Json{{"dte_ac_rms_um", u.dte_ac_rms_um}, {"mesh_force_ac_rms_kN", u.mesh_force_ac_rms_kN},
                             {"contact_loss_pct", u.contact_loss_pct}, {"reengagements", u.reengagements}};
    auto cut = [](double with, double without) { return without > 0.0 ? 100.0 * (1.0 - with / without) : 0.0; };
    j["I_dte_rms_own_pct"] = cut(t.metrics.dte_ac_rms_um, u.dte_ac_rms_um);
    j["I_mesh_force_rms_own_pct"] = cut(t.metrics.mesh_force_ac_rms_kN, u.mesh_force_ac_rms_kN);
  }
  return j;
}

// several channels: each channel's input against its bounds, each mesh's scores
void AddChannelsJson(const LearningRun& run, const LearningTrial& t, Json* j) {
  Json channels = Json::array();
  for (std::size_t c = 0; c < t.channels.size() && c < run.channels.size(); ++c) {
    const auto& a = t.channels[c];
    const std::string u = run.channels[c].unit == "kN" ? "_kN" : "_N_m";
    channels.push_back(Json{{"actuator", run.channels[c].actuator}, {"peak" + u, a.peak}, {"max_step" + u, a.max_step},
                            {"amplitude_active_pct", a.amplitude_active_pct},
                            {"increment_active_pct", a.increment_active_pct}, {"bounds_ok", a.bounds_ok}});
  }
  (*j)["channels"] = channels;
  Json meshes = Json::object();
  for (std::size_t m = 0; m < t.mesh_scores.size() && m < run.mesh_names.size(); ++m)
    meshes[run.mesh_names[m]] = ScoresJson(t.mesh_scores[m]);
  (*j)["mesh_scores"] = meshes;
}

// the channels, the meshes and the gain matrices of a multi-channel run
Json MultiChannelJson(const Config& cfg, const LearningRun& run) {
  Json channels = Json::array();
  for (const auto& c : run.channels) {
    const std::string u = c.unit == "kN" ? "_kN" : "_N_m";
    channels.push_back(Json{{"actuator", c.actuator}, {"unit", c.unit}, {"feedback_mesh", c.feedback_mesh},
                            {"u_min" + u, c.bounds.u_min}, {"u_max" + u, c.bounds.u_max}, {"du_max" + u, c.bounds.du_max}});
  }
  return Json{{"coordination", run.coordination == learner::Coordination::kJoint ? "joint" : "parallel"},
              {"measurement", cfg.measurement.dte == DteSource::kEncoders     ? "encoders"
                              : cfg.measurement.dte == DteSource::kDeflection ? "deflection"
                                                                              : "true"},
              {"channels", channels},
              {"meshes", run.mesh_names},
              {"gain_frequency_Hz", cfg.channels.gain_frequency_Hz},
              {"H_um_per_unit", run.H},
              {"G_unit_per_um", run.G}};
}

// improvement rates of a selected trial (0: the baseline itself)
Json SelectedJson(const LearningRun& run, int trial) {
  Json j{{"trial", trial}};
  if (trial == 0) {
    j["fallback_to_baseline"] = true;
    return j;
  }
  const auto& t = run.trials[static_cast<std::size_t>(trial - 1)];
  j.update(ScoresJson(t.scores));
  j["dte_ac_rms_um"] = t.metrics.dte_ac_rms_um;
  j["mesh_force_ac_rms_kN"] = t.metrics.mesh_force_ac_rms_kN;
  j["contact_loss_pct"] = t.metrics.contact_loss_pct;
  j["reengagements"] = t.metrics.reengagements;
  return j;
}

Json WindowMetrics(const TrialMetrics& m) {
  return Json{{"dte_ac_rms_um", m.dte_ac_rms_um},
              {"mesh_force_ac_rms_kN", m.mesh_force_ac_rms_kN},
              {"contact_loss_pct", m.contact_loss_pct},
              {"reengagements", m.reengagements}};
}

Json DistributionJson(const Distribution& d) {
  return Json{{"mean", d.mean}, {"median", d.median}, {"q1", d.q1}, {"q3", d.q3}, {"min", d.min}, {"max", d.max}};
}

}  // namespace

namespace {
// the command line, the time, and the commit gearsim was built from (a git checkout only)
Json InvocationJson(const Invocation& inv) {
  Json j{{"argv", inv.argv}, {"created_utc", UtcNow()}};
  if (*kGitCommit) j["git_commit"] = kGitCommit;
  return j;
}
}  // namespace

Json SummaryHeader(const Invocation& inv, const std::string& config_source, const std::string& config_hash,
                   const std::vector<std::string>& overrides) {
  return Json{{"schema_version", kSummarySchemaVersion},
              {"gearsim_version", kVersion},
              {"command", inv.command},
              {"invocation", InvocationJson(inv)},
              {"config_source", config_source},
              {"config_hash", config_hash},
              {"overrides", overrides}};
}

// what a reader of the figures needs of the config: the models chosen and the windows
static Json SetupJson(const Config& c) {
  static const char* stiffness[] = {"harmonics", "table", "iso6336"};
  static const char* profile[] = {"three_stage", "constant", "table"};
  static const char* feedback[] = {"none", "pd", "pid"};
  const GearParams& g = c.ControlledGear();  // the pair's gear, or the drivetrain's learning mesh
  Json j{{"stiffness_model", stiffness[static_cast<int>(g.stiffness_model)]},
              {"task_profile", profile[static_cast<int>(c.task.profile)]},
              {"horizon_s", c.task.horizon_s},
              {"teeth_pinion", g.teeth_pinion},
              {"learning_window",
               {{"start_s", c.learning.window_start_s}, {"end_s", c.learning.window_end_s},
                {"ramp_s", c.learning.window_ramp_s}}},
              {"settle_s", c.task.profile == SpeedProfile::kConstant ? c.task.settle_s : 0.0},
              {"windows",  // as the metrics used them: shifted by the settle time
               {{"mid_start_s", c.windows.Effective(c.task).mid_start_s},
                {"mid_end_s", c.windows.Effective(c.task).mid_end_s},
                {"steady_start_s", c.windows.Effective(c.task).steady_start_s}}},
              {"te_terms", 1 + g.te_harmonics.size() + g.te_long_period.size() + (g.te_table.empty() ? 0 : 1)},
              {"disturbance_terms", c.gear.disturbance.size()},
              {"feedback", feedback[static_cast<int>(c.control.feedback.law)]},
              {"actuator_ideal", c.control.actuator.ideal()}};
  if (!c.drivetrain.empty()) {
    const auto& d = c.drivetrain;
    Json meshes = Json::array(), bodies = Json::array(), shafts = Json::array();
    // each mesh with the phase its TVMS and TE run at (Parker and Lin's gamma, mesh cycles)
    for (const auto& m : d.meshes) meshes.push_back({{"name", m.name}, {"pinion", m.pinion}, {"gear", m.gear},
                                                     {"teeth_pinion", m.params.teeth_pinion}, {"teeth_gear", m.params.teeth_gear},
                                                     {"phase_cycles", m.phase_cycles}});
    for (const auto& b : d.bodies) bodies.push_back(b.name);
    for (const auto& s : d.shafts) shafts.push_back(s.name);
    j["drivetrain"] = {{"bodies", bodies}, {"shafts", shafts}, {"meshes", meshes}, {"drive", d.drive_body},
                       {"drive_kind", d.drive == DrivetrainParams::Drive::kMean ? "mean" : "body"}};
    // the planetary sets: each planet's angle, pin error and meshes with their phases
    if (!d.planetary_sets.empty()) {
      Json sets = Json::array();
      for (const auto& ps : d.planetary_sets) {
        Json planets = Json::array();
        for (std::size_t k = 0; k < static_cast<std::size_t>(ps.planets.count); ++k) {
          planets.push_back({{"body", ps.PlanetName(k)},
                             {"angle_deg", ps.AngleDeg(k)},
                             {"position_error_um", ps.planets.position_error_m.empty() ? 0.0 : ps.planets.position_error_m[k] * 1e6},
                             {"sun_planet", ps.SunMeshName(k)},
                             {"ring_planet", ps.RingMeshName(k)},
                             {"sun_phase_cycles", ps.SunPhaseCycles(k)},
                             {"ring_phase_cycles", ps.RingPhaseCycles(k)}});
        }
        sets.push_back({{"name", ps.name}, {"sun", ps.sun}, {"ring", ps.ring}, {"carrier", ps.carrier},
                        {"phasing", ps.phasing == PlanetarySet::Phasing::kAuto ? "auto" : "in_phase"},
                        {"teeth_sun", ps.geometry.teeth_sun}, {"teeth_ring", ps.geometry.teeth_ring},
                        {"teeth_planet", ps.planets.teeth}, {"planets", planets}});
      }
      j["drivetrain"]["planetary_sets"] = sets;
    }
    j["learning_mesh"] = d.controlled_mesh.empty() ? d.meshes.front().name : d.controlled_mesh;
  }
  return j;
}

Json SummaryHeader(const Invocation& inv, const Config& config) {
  Json j = SummaryHeader(inv, config.source, ConfigHash(config), config.overrides);
  // the pair's derived quantities; a drivetrain's learning mesh between its two bodies
  GearParams g = ApplyTerms(config.ControlledGear(), config.terms);
  if (!config.drivetrain.empty()) {
    const auto& d = config.drivetrain;
    const auto& m = d.meshes[static_cast<std::size_t>(std::max(0, d.controlled_mesh.empty() ? 0 : d.MeshIndex(d.controlled_mesh)))];
    g.inertia_pinion_kg_m2 = d.bodies[static_cast<std::size_t>(d.BodyIndex(m.pinion))].inertia_kg_m2;
    g.inertia_gear_kg_m2 = d.bodies[static_cast<std::size_t>(d.BodyIndex(m.gear))].inertia_kg_m2;
  }
  j["derived"] = DerivedJson(ComputeDerived(g));
  j["setup"] = SetupJson(config);
  return j;
}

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
  j["impacts_in_window"] = m.impacts_in_window;
  j["impact_velocity_max_m_per_s"] = m.impact_velocity_max_m_per_s;
  j["impact_velocity_mean_m_per_s"] = m.impact_velocity_mean_m_per_s;
  j["impact_energy_max_J"] = m.impact_energy_max_J;
  j["order_amplitudes"] = Json{{"mesh_orders", {1, 2, 3}},
                               {"dte_um", std::vector<double>(m.dte_order_um.begin(), m.dte_order_um.end())},
                               {"mesh_force_kN", std::vector<double>(m.force_order_kN.begin(), m.force_order_kN.end())}};
  if (!m.load_sharing.empty()) {  // a planetary structure: per carrier
    Json ls = Json::object();
    for (const auto& [carrier, factor] : m.load_sharing) ls[carrier] = factor;
    j["load_sharing_factor"] = ls;
  }
  if (!m.meshes.empty()) {
    // a drivetrain: every mesh in config order (the flat fields are the controlled mesh's)
    Json meshes = Json::array();
    for (const auto& mm : m.meshes) {
      Json one{{"name", mm.name}};
      const Json figures = MetricsJson(mm.metrics);
      for (const auto& [k, v] : figures.items()) one[k] = v;
      meshes.push_back(one);
    }
    j["meshes"] = meshes;
    Json shafts = Json::array();
    for (const auto& s : m.shafts)
      shafts.push_back({{"name", s.name}, {"torque_mean_N_m", s.torque_mean_N_m},
                        {"torque_ac_rms_N_m", s.torque_ac_rms_N_m}, {"torque_peak_N_m", s.torque_peak_N_m}});
    j["shafts"] = shafts;
  }
  return j;
}

Json StatsJson(const SolverStats& s) {
  return Json{{"steps", s.steps},           {"rhs_evals", s.rhs_evals},
              {"witness_evals", s.witness_evals}, {"root_returns", s.root_returns},
              {"reinits", s.reinits},       {"error_test_fails", s.error_test_fails},
              {"nonlinear_fails", s.nonlinear_fails}, {"wall_s", s.wall_s}};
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

Json ScoresJson(const learner::Scores& s) {
  return Json{{"I_dte_rms_pct", s.I_dte_rms},     {"I_mesh_force_rms_pct", s.I_force_rms},
              {"I_dte_p2p_pct", s.I_dte_p2p},     {"I_mesh_force_p2p_pct", s.I_force_p2p},
              {"S_RMS", s.S_rms},                 {"S_P2P", s.S_p2p},
              {"J_mid", s.J_mid},                 {"u_hf_rms_kN", s.u_hf_rms_kN},
              {"jerk_rms_kN_per_s2", s.jerk_rms_kN_per_s2}, {"C_u", s.C_u}};
}

Json RunSummary(const Invocation& inv, const Config& cfg, const LearningRun& run) {
  Json summary = SummaryHeader(inv, cfg);
  Json base = TrialJson(run.baseline);
  base["trial"] = 0;
  if (cfg.variation.on()) base["task"] = TaskJson(TrialTask(cfg, 0));  // the baseline's own task
  Json trials = Json::array({base});
  for (const auto& t : run.trials) {
    trials.push_back(LearningTrialJson(t));
    if (!run.channels.empty()) AddChannelsJson(run, t, &trials.back());
  }
  summary["trials"] = trials;
  if (!run.channels.empty()) summary["multichannel"] = MultiChannelJson(cfg, run);
  summary["rollback"] = run.rollback;
  summary["selected"] = Json{{"performance", SelectedJson(run, run.selection.performance)},
                             {"p2p", SelectedJson(run, run.selection.p2p)},
                             {"tradeoff", SelectedJson(run, run.selection.tradeoff)}};
  summary["rejected"] = run.rejected;
  Json bounds = Json::array();
  bool all_ok = true;
  for (const auto& t : run.trials) {
    bounds.push_back(Json{{"trial", t.trial}, {"max_abs_u_kN", t.input_peak_kN},
                          {"max_abs_du_kN", t.input_max_step_kN}, {"ok", t.bounds_ok}});
    all_ok = all_ok && t.bounds_ok;
  }
  summary["input_bounds"] = Json{{"u_min_kN", cfg.learning.u_min_kN}, {"u_max_kN", cfg.learning.u_max_kN},
                                 {"du_max_kN", cfg.learning.du_max_kN}, {"all_ok", all_ok}, {"trials", bounds}};
  summary["audit"] = Json{{"unsafe_executed", run.unsafe_executed}, {"unsafe_retained", run.unsafe_retained}};
  Json terminal{{"trial", run.terminal_trial}};
  terminal.update(WindowMetrics(run.MetricsOf(run.terminal_trial)));
  summary["terminal"] = terminal;
  return summary;
}

Json AblationSummary(const Invocation& inv, const Config& cfg, const std::vector<TrialOutcome>& rows) {
  Json summary = SummaryHeader(inv, cfg);
  Json cases;
  const auto plan = AblationPlan(cfg);
  if (plan.size() != rows.size()) throw std::logic_error("ablation summary: the rows are not the config's plan");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    Json j = TrialJson(rows[i]);
    const AblationRun& c = plan[i];
    j["label"] = c.label;
    j["vibro_impact"] = c.base->vibro_impact;
    // the paper's figures are the whole pair's: a case on one mesh of a drivetrain has none
    if (c.mesh.empty()) j["paper"] = PaperTable2(c.key);
    else j["mesh"] = c.mesh;
    cases[c.key] = j;
  }
  summary["cases"] = cases;
  return summary;
}

std::string AblationMarkdown(const Config& cfg, const std::vector<TrialOutcome>& rows) {
  const auto plan = AblationPlan(cfg);
  if (plan.size() != rows.size()) throw std::logic_error("ablation table: the rows are not the config's plan");
  std::ostringstream md;
  md << "# Table 2: uncontrolled ablation cases\n\n"
     << "Window 0.40-0.60 s. `paper` is Table 2 of the paper; `reference` is the conventions "
        "page's independent implementation (DTE / F / loss / re-engagements).\n\n"
     << "| case | DTE AC RMS um (paper) | F_mesh AC RMS kN (paper) | contact loss % (paper) | "
        "re-engagements (paper) | reference | converged |\n"
     << "|---|---|---|---|---|---|---|\n";
  char buf[512];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& m = rows[i].metrics;
    const AblationRun& c = plan[i];
    std::string conv = "not checked";
    if (rows[i].check) conv = rows[i].check->all_converged ? "yes" : "**no** (vibro-impact: regime only)";
    if (!c.mesh.empty()) {
      // one mesh's case: no published figures to set beside it
      std::snprintf(buf, sizeof buf, "| %s | %.2f | %.3f | %.2f | %ld | - | %s |\n", c.label.c_str(), m.dte_ac_rms_um,
                    m.mesh_force_ac_rms_kN, m.contact_loss_pct, m.reengagements, conv.c_str());
      md << buf;
      continue;
    }
    const auto& p = PaperTable2(c.key);
    std::snprintf(buf, sizeof buf, "| %s | %.2f (%.2f) | %.3f (%.3f) | %.2f (%.2f) | %ld (%.0f) | %s | %s |\n",
                  c.label.c_str(), m.dte_ac_rms_um, p["dte_ac_rms_um"].get<double>(), m.mesh_force_ac_rms_kN,
                  p["mesh_force_ac_rms_kN"].get<double>(), m.contact_loss_pct, p["contact_loss_pct"].get<double>(),
                  m.reengagements, p["reengagements"].get<double>(), ConventionsTable2(c.key).c_str(), conv.c_str());
    md << buf;
  }
  md << "\nRows marked vibro-impact (no contact damping, combined removal) are sensitive to the "
        "integrator: only their regime is meaningful. Run with `--check` to see it.\n";
  return md.str();
}

Json ModesSummary(const Invocation& inv, const Config& cfg, const ModesResult& res) {
  Json summary = SummaryHeader(inv, cfg);
  Json modes = Json::array();
  for (const auto& m : res.modes) {
    Json shape = Json::object();
    for (std::size_t i = 0; i < res.dof_names.size(); ++i) {
      // "motor.theta" -> shape["motor"]["theta_rad"]; absent DOFs are left out
      const std::string& dof = res.dof_names[i];
      const auto dot = dof.rfind('.');
      const std::string body = dof.substr(0, dot), axis = dof.substr(dot + 1);
      shape[body][axis == "theta" ? "theta_rad" : axis + "_m"] = m.shape[i];
    }
    Json energy = Json::object();
    for (const auto& [name, fraction] : m.strain_energy) energy[name] = fraction;
    modes.push_back({{"frequency_Hz", m.frequency_Hz}, {"damping_ratio", m.damping_ratio}, {"shape", shape},
                     {"strain_energy", energy}});
    if (!m.kind.empty()) {  // a planetary structure: the kind of mode and its multiplicity
      modes.back()["kind"] = m.kind;
      modes.back()["multiplicity"] = m.multiplicity;
    }
  }
  summary["modes"] = modes;
  Json meshes = Json::array();
  for (const auto& o : res.meshes) meshes.push_back({{"name", o.name}, {"mesh_Hz_per_task_rpm", o.mesh_Hz_per_task_rpm}});
  summary["meshes"] = meshes;
  summary["task_speed_rpm"] = {res.task_min_rpm, res.task_max_rpm};
  // a planetary structure: where each planet sits on its carrier, to draw the shapes on
  Json planets = Json::array();
  for (const auto& b : cfg.drivetrain.bearings)
    if (!b.on.empty())
      planets.push_back({{"body", b.body}, {"carrier", b.on}, {"position_deg", b.position_rad * 180.0 / 3.141592653589793},
                         {"radius_mm", b.radius_m * 1e3}});
  if (!planets.empty()) summary["planets"] = planets;
  return summary;
}

Json CompareSummary(const Invocation& inv, const Config& cfg, const CompareResult& res) {
  Json summary = SummaryHeader(inv, cfg);
  summary["accel_bound_rad_per_s2"] = cfg.compare.accel_bound_rad_per_s2;
  summary["force_bound_kN"] = std::max(cfg.learning.u_max_kN, -cfg.learning.u_min_kN);
  Json rows;
  for (const auto& r : res.rows) {
    Json j = TrialJson(r.trial);
    j["label"] = r.label;
    j["dte_suppression_pct"] = r.dte_suppression_pct;
    j["force_suppression_pct"] = r.force_suppression_pct;
    if (r.key == "pid" || r.key == "incremental_pid") j["peak_accel_over_bound"] = r.peak_ratio;
    if (r.key == "cf_ilc") {
      j["peak_force_over_bound"] = r.peak_ratio;
      j["trial"] = res.learning.selection.tradeoff;
    }
    j["max_speed_deviation_rad_per_s"] = r.max_speed_deviation_rad_per_s;
    rows[r.key] = j;
  }
  summary["controllers"] = rows;
  return summary;
}

BatchHeader BatchHeaderOf(const Config& config, std::uint64_t seed, long cases, const std::string& shard) {
  BatchHeader h;
  h.config_source = config.source;
  h.config_hash = ConfigHash(config);
  h.gearsim_version = kVersion;
  h.overrides = config.overrides;
  h.seed = seed;
  h.cases_requested = cases;
  h.learning_trials = config.learning.trials;
  h.shard = shard;
  h.sigma = config.perturb;
  return h;
}

namespace {
// the sigma block: its names and the members they hold
const std::vector<std::pair<const char*, double PerturbOptions::*>>& SigmaFields() {
  static const std::vector<std::pair<const char*, double PerturbOptions::*>> f = {
      {"stiffness", &PerturbOptions::sigma_stiffness},   {"speed", &PerturbOptions::sigma_speed},
      {"resistance", &PerturbOptions::sigma_resistance}, {"backlash", &PerturbOptions::sigma_backlash},
      {"damping", &PerturbOptions::sigma_damping},       {"load", &PerturbOptions::sigma_load},
      {"te", &PerturbOptions::sigma_te},                 {"inertia_pinion", &PerturbOptions::sigma_inertia_pinion},
      {"inertia_gear", &PerturbOptions::sigma_inertia_gear}, {"noise_scale_um", &PerturbOptions::noise_scale_um},
      {"factor_floor", &PerturbOptions::factor_floor}};
  return f;
}
}  // namespace

BatchHeader BatchHeaderFromJson(const Json& s) {
  BatchHeader h;
  try {
    h.config_source = s.at("config_source").get<std::string>();
    h.config_hash = s.at("config_hash").get<std::string>();
    h.gearsim_version = s.at("gearsim_version").get<std::string>();
    h.overrides = s.value("overrides", std::vector<std::string>{});
    h.seed = s.at("seed").get<std::uint64_t>();
    h.cases_requested = s.at("cases_requested").get<long>();
    h.learning_trials = s.at("learning_trials").get<int>();
    h.shard = s.value("shard", std::string());
    for (const auto& [name, member] : SigmaFields()) h.sigma.*member = s.at("sigma").at(name).get<double>();
    h.sigma.spread_scale = s.at("sigma").value("spread_scale", 1.0);  // before 0.3: always 1
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("not a perturb summary: ") + e.what());
  }
  return h;
}

Json StatisticsJson(const BatchStatistics& st) {
  Json hist;
  for (std::size_t j = 0; j < st.selected_trial_histogram.size(); ++j)
    hist[std::to_string(j)] = st.selected_trial_histogram[j];
  return Json{{"cases", st.cases},
              {"completed", st.completed},
              {"failed", st.failed},
              {"failed_cases", st.failed_cases},
              // no completed case has no distribution: null, not zeros that look like results
              {"dte_suppression_pct", st.completed ? DistributionJson(st.dte_suppression_pct) : Json()},
              {"force_suppression_pct", st.completed ? DistributionJson(st.force_suppression_pct) : Json()},
              {"both_positive", st.both_positive},
              {"dte_nonnegative", st.dte_nonnegative},
              {"force_nonnegative", st.force_nonnegative},
              {"selected_contact_loss_pct_median", st.completed ? Json(st.selected_contact_loss_pct_median) : Json()},
              {"selected_reengagements_median", st.completed ? Json(st.selected_reengagements_median) : Json()},
              {"selected_trial_histogram", hist},
              {"audit", {{"rollbacks", st.rollbacks},
                         {"unsafe_executed", st.unsafe_executed},
                         {"unsafe_retained", st.unsafe_retained},
                         {"norollback_unsafe_executed", st.norollback_unsafe_executed},
                         {"norollback_unsafe_retained", st.norollback_unsafe_retained}}},
              {"fallback_to_baseline", st.fallback_to_baseline}};
}

Json BatchSummary(const Invocation& inv, const BatchHeader& h, const BatchStatistics& stats) {
  Json j = SummaryHeader(inv, h.config_source, h.config_hash, h.overrides);
  j["seed"] = h.seed;
  j["cases_requested"] = h.cases_requested;
  j["learning_trials"] = h.learning_trials;
  if (!h.shard.empty()) j["shard"] = h.shard;
  Json sigma;
  for (const auto& [name, member] : SigmaFields()) sigma[name] = h.sigma.*member;
  sigma["spread_scale"] = h.sigma.spread_scale;  // the physical spreads above are drawn times this
  j["sigma"] = sigma;
  j["statistics"] = StatisticsJson(stats);
  return j;
}

}  // namespace gearilc::io
