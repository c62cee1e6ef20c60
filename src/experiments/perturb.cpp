#include "gearilc/experiments/perturb.hpp"


#include <algorithm>
#include <chrono>
#include <cmath>

#include "gearilc/experiments/learning.hpp"
#include "gearilc/experiments/random.hpp"

namespace gearilc {

const char* FactorGroupName(FactorGroup g) {
  switch (g) {
    case FactorGroup::kStiffness: return "stiffness";
    case FactorGroup::kSpeed: return "speed";
    case FactorGroup::kResistance: return "resistance";
    case FactorGroup::kBacklash: return "backlash";
    case FactorGroup::kDamping: return "damping";
    case FactorGroup::kLoad: return "load";
    case FactorGroup::kTe: return "te";
    case FactorGroup::kInertiaPinion: return "inertia_pinion";
    case FactorGroup::kInertiaGear: return "inertia_gear";
    case FactorGroup::kGain: return "gain";
    case FactorGroup::kRetention: return "retention";
    case FactorGroup::kCutoff: return "cutoff";
    case FactorGroup::kBounds: return "bounds";
  }
  return "unknown";
}

// draws in a fixed order from the stream (seed, case): nine physical normals, the noise,
// then the four control normals (appended, so the physical draws are those of 0.1)
CaseDraw DrawCase(const PerturbOptions& o, std::uint64_t seed, long case_index) {
  Random rng(seed, static_cast<std::uint64_t>(case_index));
  const double sigma[kNumFactorGroups] = {o.sigma_stiffness, o.sigma_speed,   o.sigma_resistance,
                                          o.sigma_backlash,  o.sigma_damping, o.sigma_load,
                                          o.sigma_te,        o.sigma_inertia_pinion, o.sigma_inertia_gear,
                                          o.sigma_gain,      o.sigma_retention, o.sigma_cutoff, o.sigma_bounds};
  CaseDraw d;
  // the physical spreads scaled together (1: as given, bit for bit)
  for (int g = 0; g < kNumPhysicalGroups; ++g)
    d.factor[static_cast<std::size_t>(g)] = std::max(1.0 + o.spread_scale * sigma[g] * rng.Normal(), o.factor_floor);
  d.noise_um = o.noise_scale_um * rng.HalfNormal();
  for (int g = kNumPhysicalGroups; g < kNumFactorGroups; ++g)
    d.factor[static_cast<std::size_t>(g)] = std::max(1.0 + sigma[g] * rng.Normal(), o.factor_floor);
  return d;
}

LearningProblem ApplyDraw(const LearningProblem& base, const CaseDraw& d, std::uint64_t seed, long case_index) {
  LearningProblem c = base;
  auto f = [&](FactorGroup g) { return d.factor[static_cast<std::size_t>(g)]; };
  // one mesh's groups: the pair's gear, or every mesh of a drivetrain
  auto mesh = [&](GearParams& g) {
    g.mesh_stiffness_N_per_m *= f(FactorGroup::kStiffness);
    for (auto& h : g.harmonics) h.amplitude_N_per_m *= f(FactorGroup::kStiffness);  // same TVMS shape
    for (auto& p : g.stiffness_table) p.y *= f(FactorGroup::kStiffness);             // same table shape
    g.iso.youngs_modulus_pinion_Pa *= f(FactorGroup::kStiffness);  // ISO 6336's c' is linear in E
    g.iso.youngs_modulus_gear_Pa *= f(FactorGroup::kStiffness);
    g.speed_linear_N_s_per_rad *= f(FactorGroup::kResistance);
    g.speed_quadratic_N_s2_per_rad2 *= f(FactorGroup::kResistance);
    g.half_backlash_m *= f(FactorGroup::kBacklash);
    g.contact_damping_N_s_per_m *= f(FactorGroup::kDamping);
    g.static_load_N *= f(FactorGroup::kLoad);
    g.te_amplitude_m *= f(FactorGroup::kTe);
    for (auto& h : g.te_harmonics) h.amplitude_m *= f(FactorGroup::kTe);
    for (auto& h : g.te_long_period) h.amplitude_m *= f(FactorGroup::kTe);
    for (auto& p : g.te_table) p.y *= f(FactorGroup::kTe);
    g.inertia_pinion_kg_m2 *= f(FactorGroup::kInertiaPinion);
    g.inertia_gear_kg_m2 *= f(FactorGroup::kInertiaGear);
  };
  c.task.ScaleSpeeds(f(FactorGroup::kSpeed));  // same profile shape
  if (c.drivetrain.empty()) {
    mesh(c.gear);
  } else {
    // a drivetrain: every mesh, every load (its magnitude and its speed terms), and the body
    // inertias, a mesh's pinion (or the drive body) by the pinion group and the rest by the gear's
    auto& d = c.drivetrain;
    for (auto& m : d.meshes) mesh(m.params);
    for (auto& l : d.loads) {
      l.torque_N_m *= f(FactorGroup::kLoad);
      l.force_N *= f(FactorGroup::kLoad);
      for (double* v : {&l.speed_linear_N_m_s_per_rad, &l.speed_quadratic_N_m_s2_per_rad2, &l.speed_linear_N_s_per_rad,
                        &l.speed_quadratic_N_s2_per_rad2})
        *v *= f(FactorGroup::kResistance);
    }
    for (auto& b : d.bodies) {
      bool pinion = b.name == d.drive_body;
      for (const auto& m : d.meshes) pinion = pinion || m.pinion == b.name;
      b.inertia_kg_m2 *= f(pinion ? FactorGroup::kInertiaPinion : FactorGroup::kInertiaGear);
    }
    // a planetary set as its expansion was drawn (a planet is its ring mesh's pinion), so the
    // case's resolved YAML shows the set it ran
    for (auto& ps : d.planetary_sets) {
      mesh(ps.sun_planet);
      mesh(ps.ring_planet);
      ps.planets.inertia_kg_m2 *= f(FactorGroup::kInertiaPinion);
    }
  }
  // the control groups: the learner's settings of this case
  auto& l = c.learning;
  l.gamma0 *= f(FactorGroup::kGain);
  l.gamma_max *= f(FactorGroup::kGain);
  l.q_f = std::clamp(1.0 - (1.0 - l.q_f) * f(FactorGroup::kRetention), 0.0, 1.0);
  l.cutoff_Hz *= f(FactorGroup::kCutoff);
  l.u_min_kN *= f(FactorGroup::kBounds);
  l.u_max_kN *= f(FactorGroup::kBounds);
  l.du_max_kN *= f(FactorGroup::kBounds);
  c.noise.amplitude_um = d.noise_um;
  // the noise stream of each case is its own, and still a function of (seed, case) only
  c.noise.seed = Random(seed ^ 0x6E6F697365ULL, static_cast<std::uint64_t>(case_index)).Next() >> 1;
  return c;
}

CaseRecord RunCase(const LearningProblem& base, const PerturbOptions& options, std::uint64_t seed, long case_index, const CaseObserver& observe) {
  RequireValid(options.Check());
  RequireValid(CheckOneTask(base, "perturb"));
  const auto start = std::chrono::steady_clock::now();
  CaseRecord r;
  r.index = case_index;
  r.draw = DrawCase(options, seed, case_index);
  LearningProblem cfg = ApplyDraw(base, r.draw, seed, case_index);
  try {
    // the full CF-ILC learning (its trial 0 is the paired baseline) ...
    cfg.learning.rollback = true;
    LearningRun rb = RunLearning(cfg);
    // ... and the rollback-disabled audit on the same sampled plant (without learning trials
    // it has nothing to judge: its counts are the rollback run's zeros)
    LearningProblem nr_cfg = cfg;
    nr_cfg.learning.rollback = false;
    const LearningRun nr = cfg.learning.trials > 0 ? RunLearning(nr_cfg, false, &rb) : LearningRun{};
    const auto& b = rb.baseline.metrics;
    r.baseline = {b.dte_ac_rms_um, b.mesh_force_ac_rms_kN, b.contact_loss_pct, b.reengagements};
    r.selected_trial = rb.selection.tradeoff;
    const TrialMetrics& s = rb.MetricsOf(r.selected_trial);
    r.selected = {s.dte_ac_rms_um, s.mesh_force_ac_rms_kN, s.contact_loss_pct, s.reengagements};
    if (r.selected_trial > 0) {
      const auto& sc = rb.trials[static_cast<std::size_t>(r.selected_trial - 1)].scores;
      r.dte_suppression_pct = sc.I_dte_rms;
      r.force_suppression_pct = sc.I_force_rms;
    }
    r.rollbacks = static_cast<long>(rb.rejected.size());
    r.unsafe_executed = rb.unsafe_executed;
    r.unsafe_retained = rb.unsafe_retained;
    r.nr_unsafe_executed = nr.unsafe_executed;
    r.nr_unsafe_retained = nr.unsafe_retained;
    // the rollback run's integration (the no-rollback audit replays its first trials, so its
    // records' times are not all its own: a learning case's overhead reads high by its share)
    r.integration_s = rb.results[0].stats.wall_s;
    for (const auto& t : rb.trials) r.integration_s += t.stats.wall_s;
    if (observe) observe(r, cfg, rb);
  } catch (const SolverFailure& e) {
    r.failed = true;
    r.failure = e.what();
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

BatchStatistics ComputeBatchStatistics(const std::vector<CaseRecord>& cases, int learning_trials) {
  BatchStatistics st;
  std::vector<double> dte, force, loss, reeng;
  st.selected_trial_histogram.assign(static_cast<std::size_t>(learning_trials) + 1, 0);
  for (const auto& c : cases) {
    if (c.failed) {
      ++st.failed;
      st.failed_cases.push_back(c.index);
      continue;
    }
    dte.push_back(c.dte_suppression_pct);
    force.push_back(c.force_suppression_pct);
    loss.push_back(c.selected.contact_loss_pct);
    reeng.push_back(static_cast<double>(c.selected.reengagements));
    if (c.dte_suppression_pct > 0 && c.force_suppression_pct > 0) ++st.both_positive;
    if (c.dte_suppression_pct >= 0) ++st.dte_nonnegative;
    if (c.force_suppression_pct >= 0) ++st.force_nonnegative;
    if (c.selected_trial == 0) ++st.fallback_to_baseline;
    if (c.selected_trial >= 0 && c.selected_trial <= learning_trials)
      ++st.selected_trial_histogram[static_cast<std::size_t>(c.selected_trial)];
    st.unsafe_executed += c.unsafe_executed;
    st.unsafe_retained += c.unsafe_retained;
    st.norollback_unsafe_executed += c.nr_unsafe_executed;
    st.norollback_unsafe_retained += c.nr_unsafe_retained;
    st.rollbacks += c.rollbacks;
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;  // case order: reproducible
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  };
  auto dist = [&](const std::vector<double>& v) {
    Distribution d;
    d.mean = mean(v);
    d.median = Percentile(v, 50);
    d.q1 = Percentile(v, 25);
    d.q3 = Percentile(v, 75);
    d.min = v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
    d.max = v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
    return d;
  };
  st.cases = static_cast<long>(cases.size());
  st.completed = static_cast<long>(dte.size());
  st.dte_suppression_pct = dist(dte);
  st.force_suppression_pct = dist(force);
  st.selected_contact_loss_pct_median = Percentile(loss, 50);
  st.selected_reengagements_median = Percentile(reeng, 50);
  return st;
}

}  // namespace gearilc
