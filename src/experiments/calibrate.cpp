#include "gearilc/experiments/calibrate.hpp"

// GCC 12 warns -Wrestrict inside std::string concatenation at -O2 (a known false positive,
// GCC bug 105329); the strings built here are ordinary
#pragma GCC diagnostic ignored "-Wrestrict"

#include <Eigen/Dense>
#include <nlopt.hpp>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <thread>

#include "gearilc/config/error.hpp"
#include "gearilc/experiments/ablate.hpp"
#include "gearilc/experiments/trial.hpp"
#include "gearilc/integrate/signals.hpp"

namespace gearilc {

namespace {
constexpr double kFailedCost = 1e6;  // an evaluation whose solver failed: far worse than any fit
}  // namespace

std::vector<std::string> MetricNames() {
  std::vector<std::string> names;
  for (const auto& d : MetricDescriptors()) names.push_back(d.name);
  return names;
}

std::string CalibrationTarget::Describe() const {
  if (is_trace()) return case_name + " " + column + " from " + trace_file;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return case_name + " " + metric + " = " + buf;
}

std::vector<std::string> CalibrationOverrides(const CalibrationSpec& spec, const std::vector<double>& x) {
  std::vector<std::string> o;
  char buf[40];
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    *std::to_chars(buf, buf + sizeof buf - 1, x[i]).ptr = '\0';
    o.push_back(spec.parameters[i].key + "=" + buf);
  }
  return o;
}

namespace {

// the RMS difference of a series against the simulated one at its times (linear between
// samples), relative to the measured RMS
double SeriesResidual(const Trace& tr, const CalibrationTarget& t) {
  const auto column = ColumnValues(tr, t.column);  // gearsim calibrate checks it before any search
  if (!column) throw std::invalid_argument("trace target column '" + t.column + "': the trial has no such column");
  const std::vector<double>& sim = *column;
  const double dt = tr.t_s[1] - tr.t_s[0];
  double sq = 0, ref = 0;
  long n = 0;
  for (std::size_t i = 0; i < t.t_s.size(); ++i) {
    const double u = t.t_s[i] / dt;
    if (u < 0 || u > static_cast<double>(tr.size() - 1)) continue;
    const auto k = std::min(static_cast<std::size_t>(u), tr.size() - 2);
    const double f = u - static_cast<double>(k);
    const double s = sim[k] + f * (sim[k + 1] - sim[k]);
    sq += (s - t.y[i]) * (s - t.y[i]);
    ref += t.y[i] * t.y[i];
    ++n;
  }
  if (n == 0) return 0.0;
  const double rms = std::sqrt(sq / static_cast<double>(n));
  return t.relative ? rms / std::max(1e-300, std::sqrt(ref / static_cast<double>(n))) : rms;
}

}  // namespace

Evaluation Evaluate(const ProblemMaker& make, const CalibrationSpec& spec, const std::vector<double>& x, int jobs) {
  Evaluation e;
  e.x = x;
  std::vector<std::string> cases;
  for (const auto& t : spec.targets)
    if (std::find(cases.begin(), cases.end(), t.case_name) == cases.end()) cases.push_back(t.case_name);
  std::map<std::string, TrialOutcome> out;
  std::vector<std::string> failures(cases.size());
  std::vector<TrialOutcome> results(cases.size());
  try {
    const LearningProblem base = make(CalibrationOverrides(spec, x));
    std::vector<std::thread> pool;
    std::atomic<std::size_t> next{0};
    auto worker = [&]() {
      for (std::size_t i = next++; i < cases.size(); i = next++) {
        LearningProblem c = base;
        for (const auto& a : AblationCases())
          if (a.key == cases[i]) a.Apply(&c);
        try {
          results[i] = RunTrial(c, cases[i], false);
        } catch (const SolverFailure& f) {
          failures[i] = cases[i] + ": " + f.what();
        }
      }
    };
    const int n = std::max(1, std::min<int>(jobs, static_cast<int>(cases.size())));
    for (int t = 0; t < n; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  } catch (const ConfigError& err) {
    failures.push_back(std::string("the config: ") + err.what());
  }
  for (const auto& f : failures)
    if (!f.empty()) {
      e.failed = true;
      e.failure += (e.failure.empty() ? "" : "; ") + f;
    }
  if (e.failed) {
    e.cost = kFailedCost;
    return e;
  }
  for (std::size_t i = 0; i < cases.size(); ++i) out.emplace(cases[i], std::move(results[i]));
  for (const auto& t : spec.targets) {
    const TrialOutcome& o = out.at(t.case_name);
    double sim = 0, r = 0;
    if (t.is_trace()) {
      sim = SeriesResidual(o.result.trace, t);
      r = sim;
    } else {
      sim = *MetricByName(o.metrics, t.metric);
      r = t.relative ? (sim - t.value) / std::max(1e-300, std::fabs(t.value)) : sim - t.value;
    }
    e.simulated.push_back(sim);
    e.residuals.push_back(std::sqrt(t.weight) * r);
    e.cost += e.residuals.back() * e.residuals.back();
  }
  return e;
}

namespace {

// the search's coordinates: the unit cube of the bounds, log-scaled where asked
double ToUnit(const CalibrationParameter& p, double x) {
  if (p.log) return (std::log(x) - std::log(p.min)) / (std::log(p.max) - std::log(p.min));
  return (x - p.min) / (p.max - p.min);
}
double FromUnit(const CalibrationParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (p.log) return std::exp(std::log(p.min) + u * (std::log(p.max) - std::log(p.min)));
  return p.min + u * (p.max - p.min);
}

const char* NloptName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval_reached";
    case nlopt::FTOL_REACHED: return "ftol_reached";
    case nlopt::XTOL_REACHED: return "xtol_reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval_reached";
    case nlopt::MAXTIME_REACHED: return "maxtime_reached";
    case nlopt::ROUNDOFF_LIMITED: return "roundoff_limited";
    default: return "failure";
  }
}

struct Search {
  const ProblemMaker& make;
  const CalibrationSpec& spec;
  int jobs;
  EvaluationStore* store;
  const std::function<void(const CalibrationProgress&)>& progress;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  long evaluations = 0, replayed = 0, budget = 0;
  Evaluation best{};
  bool have_best = false;
  std::vector<double> history{};
  const char* stage = "";

  std::set<std::vector<double>> computed_here{};  // a point asked twice in one run is no replay

  Evaluation At(const std::vector<double>& x) {
    ++evaluations;
    if (auto e = store->Find(x)) {
      if (!computed_here.count(x)) ++replayed;  // from an earlier run's journal
      return *e;
    }
    Evaluation e = Evaluate(make, spec, x, jobs);
    store->Save(e);
    computed_here.insert(x);
    return e;
  }
  double Objective(const std::vector<double>& u) {
    std::vector<double> x(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) x[i] = FromUnit(spec.parameters[i], u[i]);
    const Evaluation e = At(x);
    if (!have_best || e.cost < best.cost) {
      best = e;
      have_best = true;
    }
    history.push_back(best.cost);
    if (progress) {
      CalibrationProgress p;
      p.evaluations = evaluations;
      p.budget = budget;
      p.replayed = replayed;
      p.best_cost = best.cost;
      p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      p.stage = stage;
      progress(p);
    }
    return e.cost;
  }
};

}  // namespace

CalibrationResult Calibrate(const ProblemMaker& make, const CalibrationSpec& spec, const std::vector<double>& x0,
                            int jobs, EvaluationStore* store,
                            const std::function<void(const CalibrationProgress&)>& progress) {
  const std::size_t n = spec.parameters.size();
  const long global = spec.global_evaluations > 0 ? spec.global_evaluations : 30 * static_cast<long>(n);
  const long local = spec.local_evaluations > 0 ? spec.local_evaluations : 60 * static_cast<long>(n);
  Search s{make, spec, jobs, store, progress};
  s.budget = 1 + global + local + 2 * static_cast<long>(n);
  CalibrationResult r;
  std::vector<double> u0(n);
  for (std::size_t i = 0; i < n; ++i) u0[i] = std::clamp(ToUnit(spec.parameters[i], x0[i]), 0.0, 1.0);
  s.stage = "initial";
  s.Objective(u0);
  r.initial = s.best;

  auto objective = [](const std::vector<double>& u, std::vector<double>&, void* data) {
    return static_cast<Search*>(data)->Objective(u);
  };
  // the global stage: controlled random search with local mutation, seeded
  nlopt::srand(spec.seed);
  std::vector<double> u = u0;
  double f = 0;
  {
    s.stage = "global";
    nlopt::opt g(nlopt::GN_CRS2_LM, static_cast<unsigned>(n));
    g.set_lower_bounds(std::vector<double>(n, 0.0));
    g.set_upper_bounds(std::vector<double>(n, 1.0));
    g.set_min_objective(objective, &s);
    g.set_maxeval(static_cast<int>(global));
    const long before = s.evaluations;
    try {
      r.global_result = NloptName(g.optimize(u, f));
    } catch (const std::exception& e) {
      r.global_result = std::string("stopped: ") + e.what();
    }
    r.global_evaluations = s.evaluations - before;
  }
  // the local stage from the best point found
  for (std::size_t i = 0; i < n; ++i) u[i] = std::clamp(ToUnit(spec.parameters[i], s.best.x[i]), 0.0, 1.0);
  {
    s.stage = "local";
    nlopt::opt l(nlopt::LN_BOBYQA, static_cast<unsigned>(n));
    l.set_lower_bounds(std::vector<double>(n, 0.0));
    l.set_upper_bounds(std::vector<double>(n, 1.0));
    l.set_min_objective(objective, &s);
    l.set_maxeval(static_cast<int>(local));
    l.set_xtol_rel(1e-6);
    l.set_ftol_abs(1e-12);
    l.set_initial_step(std::vector<double>(n, 0.05));
    const long before = s.evaluations;
    try {
      r.local_result = NloptName(l.optimize(u, f));
    } catch (const std::exception& e) {
      r.local_result = std::string("stopped: ") + e.what();
    }
    r.local_evaluations = s.evaluations - before;
  }
  r.best = s.best;
  r.best_cost_history = s.history;

  // the Gauss-Newton covariance at the optimum: central differences of the residuals in the
  // file's units (one-sided at a bound), C = tol^2 (J^T J)^+
  s.stage = "jacobian";
  const std::size_t m = spec.targets.size();
  Eigen::MatrixXd J(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n));
  const long before = s.evaluations;
  bool jacobian_ok = !r.best.failed;
  for (std::size_t j = 0; j < n && jacobian_ok; ++j) {
    const auto& p = spec.parameters[j];
    const double h = 1e-3 * (p.max - p.min);
    std::vector<double> lo = r.best.x, hi = r.best.x;
    hi[j] = std::min(p.max, r.best.x[j] + h);
    lo[j] = std::max(p.min, r.best.x[j] - h);
    const Evaluation a = s.At(lo), b = s.At(hi);
    if (a.failed || b.failed) {
      jacobian_ok = false;
      break;
    }
    for (std::size_t i = 0; i < m; ++i)
      J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (b.residuals[i] - a.residuals[i]) / (hi[j] - lo[j]);
  }
  r.jacobian_evaluations = s.evaluations - before;
  r.evaluations = s.evaluations;
  r.replayed = s.replayed;
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  r.std.assign(n, inf);
  r.correlation.assign(n, std::vector<double>(n, nan));
  if (jacobian_ok) {
    // a parameter no target changes with has no variance at all; the rest share
    // C = tol^2 (J^T J + eps I)^-1, eps a round-off's worth of the largest eigenvalue, so a
    // nearly free combination shows as a std wider than the range rather than as a failure
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const double top = JtJ.diagonal().cwiseAbs().maxCoeff();
    std::vector<bool> seen(n, false);
    for (std::size_t j = 0; j < n; ++j) seen[j] = J.col(static_cast<Eigen::Index>(j)).cwiseAbs().maxCoeff() > 0.0;
    if (top > 0.0) {
      const Eigen::MatrixXd reg =
          JtJ + 1e-12 * top * Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
      const Eigen::MatrixXd C = spec.target_tolerance * spec.target_tolerance * reg.ldlt().solve(
          Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n)));
      for (std::size_t i = 0; i < n; ++i)
        if (seen[i]) r.std[i] = std::sqrt(std::max(0.0, C(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i))));
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = 0; k < n; ++k)
          if (std::isfinite(r.std[i]) && std::isfinite(r.std[k]) && r.std[i] > 0 && r.std[k] > 0)
            r.correlation[i][k] = C(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) / (r.std[i] * r.std[k]);
    }
  } else {
    r.warnings.push_back("the covariance is unknown: an evaluation next to the optimum failed");
  }
  r.at_bound.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = spec.parameters[i];
    const double tol = 1e-4 * (p.max - p.min);
    r.at_bound[i] = r.best.x[i] <= p.min + tol || r.best.x[i] >= p.max - tol;
    if (r.at_bound[i]) r.warnings.push_back(p.key + " ends at a bound: widen [min, max] or fix it");
    if (!std::isfinite(r.std[i]))
      r.warnings.push_back(p.key + " is not identifiable from these targets (no target changes with it at the optimum)");
    else if (r.std[i] > p.max - p.min)
      r.warnings.push_back(p.key + " is not identifiable from these targets (std larger than its range)");
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = i + 1; k < n; ++k)
      if (std::isfinite(r.correlation[i][k]) && std::fabs(r.correlation[i][k]) > 0.95) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.3f", r.correlation[i][k]);
        r.warnings.push_back(spec.parameters[i].key + " and " + spec.parameters[k].key + " are correlated (" + buf +
                             "): the targets fix a combination of them, not each");
      }
  return r;
}

}  // namespace gearilc
