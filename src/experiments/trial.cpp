#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gearilc/experiments/trial.hpp"

#include "gearilc/config/error.hpp"

#include "gearilc/experiments/control.hpp"

namespace gearilc {

Plant MakePlant(const TrialProblem& c) { return Plant(ApplyTerms(c.gear, c.terms), c.task); }

std::unique_ptr<const HybridSystem> MakeSystem(const TrialProblem& c) {
  if (c.drivetrain.empty()) return std::make_unique<Plant>(MakePlant(c));
  return std::make_unique<Drivetrain>(DrivetrainOf(c), c.task);
}

DrivetrainParams DrivetrainOf(const TrialProblem& c) {
  if (!c.drivetrain.empty()) {
    DrivetrainParams p = c.drivetrain;
    for (auto& m : p.meshes) m.params = ApplyTerms(m.params, BothTerms(c.terms, m.terms));
    // speed resistance off: every load's speed terms, or a mesh's line-of-action loads' alone
    for (auto& l : p.loads) {
      const int m = l.mesh.empty() ? -1 : p.MeshIndex(l.mesh);  // a line-of-action load's mesh
      const bool off = !c.terms.speed_resistance || (m >= 0 && !p.meshes[static_cast<std::size_t>(m)].terms.speed_resistance);
      if (off)
        l.speed_linear_N_m_s_per_rad = l.speed_quadratic_N_m_s2_per_rad2 = l.speed_linear_N_s_per_rad =
            l.speed_quadratic_N_s2_per_rad2 = 0.0;
    }
    return p;
  }
  // the paper's pair: two bodies, one mesh, its load on the line of action
  const GearParams g = ApplyTerms(c.gear, c.terms);
  DrivetrainParams p;
  p.bodies = {{"pinion", g.inertia_pinion_kg_m2, 0.0, {}}, {"gear", g.inertia_gear_kg_m2, 0.0, {}}};
  DrivetrainMesh m;
  m.name = "mesh";
  m.pinion = "pinion";
  m.gear = "gear";
  m.params = g;
  p.meshes = {m};
  DrivetrainLoad l;
  l.mesh = "mesh";
  l.force_N = g.static_load_N;
  l.speed_linear_N_s_per_rad = g.speed_linear_N_s_per_rad;
  l.speed_quadratic_N_s2_per_rad2 = g.speed_quadratic_N_s2_per_rad2;
  p.loads = {l};
  p.drive_body = "pinion";
  return p;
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
  // the flat figures, then every drivetrain mesh's, named "<mesh>.<metric>"
  auto compare = [&](const TrialMetrics& x, const TrialMetrics& y, const std::string& prefix) {
    const auto a = MetricValues(x), b = MetricValues(y);
    for (std::size_t i = 0; i < a.size(); ++i) {
      MetricCheck m{prefix + a[i].first, a[i].second, b[i].second, RelativeChange(a[i].second, b[i].second), false};
      m.converged = m.rel_change <= options.rel_threshold;
      r.all_converged = r.all_converged && m.converged;
      r.metrics.push_back(m);
    }
  };
  compare(nominal, tight, "");
  for (std::size_t i = 0; i < nominal.meshes.size() && i < tight.meshes.size(); ++i)
    compare(nominal.meshes[i].metrics, tight.meshes[i].metrics, nominal.meshes[i].name + ".");
  return r;
}

TrialResult SimulateTightened(const HybridSystem& plant, const TrialProblem& problem, const TrialInput& input) {
  const Numerics tight = problem.numerics.Tightened(problem.check.tighten_factor);
  try {
    return SimulateWithChannel(plant, problem.sampling, tight, problem.control, input);
  } catch (const SolverFailure& e) {
    char ctx[96];
    std::snprintf(ctx, sizeof ctx, "in the --check repeat (tolerances / %g)", problem.check.tighten_factor);
    throw e.In(ctx);
  }
}

TrialMetrics MetricsOf(const TrialResult& result, const TrialProblem& problem) {
  const Windows w = problem.windows.Effective(problem.task);
  const auto& d = problem.drivetrain;
  if (d.empty() || result.trace.meshes.empty())
    return ComputeMetrics(result, w, problem.sampling, ExcitedOrdersOf(problem.gear));
  // a drivetrain: each mesh on its own signals and events, the controlled one's as the flat figures
  TrialMetrics flat;
  std::vector<MeshMetrics> meshes;
  const int controlled = d.controlled_mesh.empty() ? 0 : d.MeshIndex(d.controlled_mesh);
  for (std::size_t m = 0; m < d.meshes.size(); ++m) {
    const TrialMetrics mm = ComputeMetrics(MeshView(result, static_cast<int>(m)), w, problem.sampling,
                                           ExcitedOrdersOf(ApplyTerms(d.meshes[m].params, BothTerms(problem.terms, d.meshes[m].terms))));
    if (static_cast<int>(m) == controlled) flat = mm;
    meshes.push_back({d.meshes[m].name, mm});
  }
  flat.meshes = std::move(meshes);
  const SampleRange win = SamplesBetween(w.mid_start_s, w.mid_end_s, problem.sampling, static_cast<long>(result.trace.size()));
  for (std::size_t s = 0; s < d.shafts.size() && s < result.trace.shafts.size(); ++s)
    flat.shafts.push_back(ShaftMetricsOf(d.shafts[s].name, result.trace.shafts[s].torque_N_m, win));
  // load sharing: per planetary set, and per carrier for the planets written out by hand on
  // it, their planets' mean sun-planet force (the mesh a planet is the gear of)
  for (const auto& carrier : d.bodies) {
    std::vector<std::string> groups;  // "" : the hand-written planets; else a set's name
    for (const auto& b : d.bearings)
      if (b.on == carrier.name && std::find(groups.begin(), groups.end(), b.set) == groups.end()) groups.push_back(b.set);
    for (const std::string& group : groups) {
      std::vector<double> means;
      for (const auto& b : d.bearings) {
        if (b.on != carrier.name || b.set != group) continue;
        for (std::size_t m = 0; m < d.meshes.size() && m < result.trace.meshes.size(); ++m) {
          if (d.meshes[m].gear != b.body) continue;
          const auto& F = result.trace.meshes[m].F_mesh_N;
          double sum = 0.0;
          for (long k = win.begin; k <= win.end; ++k) sum += F[static_cast<std::size_t>(k)];
          means.push_back(std::fabs(sum / static_cast<double>(win.count())));
        }
      }
      if (means.size() < 2) continue;
      double total = 0.0, largest = 0.0;
      for (double v : means) total += v, largest = std::max(largest, v);
      const double avg = total / static_cast<double>(means.size());
      flat.load_sharing.push_back({group.empty() ? carrier.name : group, avg > 0.0 ? largest / avg : 1.0});
    }
  }
  return flat;
}

TrialOutcome RunTrial(const TrialProblem& problem, const std::string& name, bool check,
                      const TrialInput& input) {
  RequireValid(problem);
  const auto system = MakeSystem(problem);
  const HybridSystem& plant = *system;
  TrialOutcome out;
  out.name = name;
  out.result = SimulateWithChannel(plant, problem.sampling, problem.numerics, problem.control, input);
  out.metrics = MetricsOf(out.result, problem);
  if (check) {
    // the same trial at tolerances tightened by the configured factor
    const TrialResult r = SimulateTightened(plant, problem, input);
    out.check = CompareMetrics(out.metrics, MetricsOf(r, problem), problem.check);
  }
  return out;
}

}  // namespace gearilc
