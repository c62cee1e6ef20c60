#include "gearilc/experiments/sweep.hpp"

// GCC 12 warns -Wrestrict inside std::string concatenation at -O2 (a known false positive,
// GCC bug 105329); the strings built here are ordinary
#pragma GCC diagnostic ignored "-Wrestrict"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>

#include "gearilc/config/error.hpp"
#include "gearilc/experiments/learning.hpp"
#include "gearilc/experiments/trial.hpp"

namespace gearilc {

long SweepSpec::Points() const {
  if (design) return design->Rows();
  // checked: four axes of 65536 values are 2^64 points, which a long would wrap to 0
  long n = 1;
  for (const auto& a : axes)
    if (__builtin_mul_overflow(n, static_cast<long>(a.values.size()), &n)) return std::numeric_limits<long>::max();
  return axes.empty() ? 0 : n;
}

long SweepSpec::Items() const {
  switch (continuation) {
    case Continuation::kNone: return Points();
    case Continuation::kBoth: return 2;
    default: return 1;
  }
}

std::vector<double> SweepSpec::ValuesAt(long p) const {
  if (design) return design->Row(p);
  std::vector<double> v(axes.size());
  for (std::size_t i = axes.size(); i-- > 0;) {
    const long n = static_cast<long>(axes[i].values.size());
    v[i] = axes[i].values[static_cast<std::size_t>(p % n)];
    p /= n;
  }
  return v;
}

std::vector<std::string> SweepSpec::OverridesAt(long p) const {
  const auto v = ValuesAt(p);
  std::vector<std::string> o;
  char buf[64];
  for (std::size_t i = 0; i < axes.size(); ++i) {
    // the shortest decimal that reads back to the value, as a user would type it
    if (axes[i].integer) std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(std::llround(v[i])));
    else *std::to_chars(buf, buf + sizeof buf - 1, v[i]).ptr = '\0';
    o.push_back(axes[i].key + "=" + buf);
  }
  return o;
}

const char* const kSweepFigures[10] = {"dte_ac_rms_um",       "mesh_force_ac_rms_kN",       "dte_p2p_um",
                                      "mesh_force_p2p_kN",   "mesh_force_peak_kN",         "contact_loss_pct",
                                      "reengagements",       "impacts_in_window",          "impact_velocity_max_m_per_s",
                                      "impact_energy_max_J"};

PointOutputs OutputsOf(const SweepSpec& spec, const std::vector<SweepPoint>& points) {
  PointOutputs out;
  // the names (of meshes, of planetary sets) of the first point that ran and has any, as
  // sweep.csv takes them
  auto first_names = [&](std::vector<std::string> (*names)(const TrialMetrics&)) {
    for (const auto& p : points)
      if (!p.failed && !names(p.metrics).empty()) return names(p.metrics);
    return std::vector<std::string>{};
  };
  const auto meshes = first_names([](const TrialMetrics& m) {
    std::vector<std::string> n;
    for (const auto& mm : m.meshes) n.push_back(mm.name);
    return n;
  });
  // a figure of a mesh or set by its name (absent: the point has none of that name)
  using Get = std::function<std::optional<double>(const SweepPoint&)>;
  std::vector<Get> get;
  auto add = [&](std::string name, Get g) {
    out.names.push_back(std::move(name));
    get.push_back(std::move(g));
  };
  for (const char* f : kSweepFigures) add(f, [f](const SweepPoint& p) { return MetricByName(p.metrics, f).value_or(0.0); });
  for (const auto& mesh : meshes)
    for (const char* f : kSweepFigures)
      add(mesh + "." + f, [mesh, f](const SweepPoint& p) -> std::optional<double> {
        for (const auto& mm : p.metrics.meshes)
          if (mm.name == mesh) return MetricByName(mm.metrics, f);
        return std::nullopt;
      });
  for (int k = 0; k < kSweepOrders; ++k)
    add("dte_order_" + std::to_string(k + 1) + "_um", [k](const SweepPoint& p) { return p.dte_order_um[static_cast<std::size_t>(k)]; });
  for (int k = 0; k < kSweepOrders; ++k)
    add("force_order_" + std::to_string(k + 1) + "_kN", [k](const SweepPoint& p) { return p.force_order_kN[static_cast<std::size_t>(k)]; });
  const auto sets = first_names([](const TrialMetrics& m) {
    std::vector<std::string> n;
    for (const auto& ls : m.load_sharing) n.push_back(ls.first);
    return n;
  });
  for (const auto& set : sets)
    add("load_sharing_factor." + set, [set](const SweepPoint& p) -> std::optional<double> {
      for (const auto& [name, factor] : p.metrics.load_sharing)
        if (name == set) return factor;
      return std::nullopt;
    });
  if (spec.learning) {
    add("selected_trial", [](const SweepPoint& p) { return static_cast<double>(p.selected_trial); });
    add("selected_dte_ac_rms_um", [](const SweepPoint& p) { return p.selected.dte_ac_rms_um; });
    add("selected_mesh_force_ac_rms_kN", [](const SweepPoint& p) { return p.selected.mesh_force_ac_rms_kN; });
    add("selected_contact_loss_pct", [](const SweepPoint& p) { return p.selected.contact_loss_pct; });
    add("selected_reengagements", [](const SweepPoint& p) { return static_cast<double>(p.selected.reengagements); });
    add("dte_suppression_pct", [](const SweepPoint& p) { return p.dte_suppression_pct; });
    add("force_suppression_pct", [](const SweepPoint& p) { return p.force_suppression_pct; });
  }
  out.values.assign(out.names.size(), std::vector<double>(points.size(), 0.0));
  out.absent.assign(out.names.size(), std::vector<bool>(points.size(), false));
  for (std::size_t q = 0; q < points.size(); ++q) {
    out.failed.push_back(points[q].failed);
    for (std::size_t n = 0; n < get.size(); ++n) {
      const auto v = get[n](points[q]);
      out.values[n][q] = v.value_or(0.0);
      out.absent[n][q] = !v && !points[q].failed;
    }
  }
  return out;
}

std::vector<OutputIndices> AnalyzeSweep(const SweepSpec& spec, const std::vector<SweepPoint>& points) {
  if (!spec.design) throw std::logic_error("AnalyzeSweep: a sweep without a design");
  const PointOutputs o = OutputsOf(spec, points);
  std::vector<OutputIndices> out;
  for (std::size_t n = 0; n < o.names.size(); ++n) {
    std::vector<bool> missing = o.failed;
    for (std::size_t q = 0; q < missing.size(); ++q) missing[q] = missing[q] || o.absent[n][q];
    out.push_back(Analyze(*spec.design, o.names[n], o.values[n], missing));
  }
  return out;
}

namespace {

void Orders(const TrialMetrics& m, SweepPoint* pt) {
  for (int k = 0; k < kSweepOrders; ++k) {
    pt->dte_order_um[static_cast<std::size_t>(k)] = m.dte_order_um[static_cast<std::size_t>(k)];
    pt->force_order_kN[static_cast<std::size_t>(k)] = m.force_order_kN[static_cast<std::size_t>(k)];
  }
}

// one point; x0: the continuation's start (none: the nominal initial state); returns the
// state the trial ended in
std::optional<StateVector> RunPoint(const ProblemMaker& make, const SweepSpec& spec, long p, int branch,
                                    const std::optional<StateVector>& x0, SweepPoint* pt) {
  const auto start = std::chrono::steady_clock::now();
  pt->point = p;
  pt->branch = branch;
  pt->values = spec.ValuesAt(p);
  std::optional<StateVector> end;
  try {
    const LearningProblem c = make(spec.OverridesAt(p));
    RequireValid(CheckOneTask(c, "sweep"));
    if (spec.learning) {
      const LearningRun run = RunLearning(c, false);
      pt->metrics = run.baseline.metrics;
      Orders(run.baseline.metrics, pt);
      pt->selected_trial = run.selection.tradeoff;
      pt->selected = run.MetricsOf(pt->selected_trial);
      if (pt->selected_trial > 0) {
        const auto& sc = run.trials[static_cast<std::size_t>(pt->selected_trial - 1)].scores;
        pt->dte_suppression_pct = sc.I_dte_rms;
        pt->force_suppression_pct = sc.I_force_rms;
      }
    } else {
      TrialInput in;
      if (x0) {
        // carry the vibration and the phase; the speed is the new point's own
        const StateVector s = MakeSystem(c)->InitialState();
        in.x0 = *x0;
        in.x0->back() = s.back();
      }
      const TrialOutcome o = RunTrial(c, "point", false, in);
      pt->metrics = o.metrics;
      Orders(o.metrics, pt);
      end = o.result.final_state;
    }
  } catch (const SolverFailure& e) {
    pt->failed = true;
    pt->failure = e.what();
  } catch (const ConfigError& e) {
    // a point of a large grid that the up-front check did not load (cmd_sweep's PointsToCheck)
    pt->failed = true;
    pt->failure = std::string("bad config: ") + e.what();
  }
  pt->wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return end;
}

}  // namespace

SweepItem RunSweepItem(const ProblemMaker& make, const SweepSpec& spec, long item) {
  SweepItem out;
  out.index = item;
  if (spec.continuation == Continuation::kNone) {
    SweepPoint pt;
    RunPoint(make, spec, item, 0, std::nullopt, &pt);
    out.points.push_back(std::move(pt));
    return out;
  }
  // a branch: up is the values in the order given, down the reverse
  const bool down = spec.continuation == Continuation::kDown || (spec.continuation == Continuation::kBoth && item == 1);
  const long n = spec.Points();
  std::optional<StateVector> x;
  for (long i = 0; i < n; ++i) {
    SweepPoint pt;
    x = RunPoint(make, spec, down ? n - 1 - i : i, down ? 2 : 1, x, &pt);
    out.points.push_back(std::move(pt));
  }
  return out;
}

}  // namespace gearilc
