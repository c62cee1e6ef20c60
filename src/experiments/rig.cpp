#include "gearilc/experiments/rig.hpp"

#include "gearilc/model/mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gearilc {

namespace {

// contact is judged where the estimated force exceeds this share of the load: a free flight
// (F = 0) reads a few percent of the load (the second difference at the grid's rate, the load
// at the task's speed rather than the actual one). Against the plant's own contact (mid
// window, measured 2026-12-24 from gearsim.simulate records): nominal 4.55 % against 3.10 %
// (42 re-engagements against 30); 25 um TE and 3000 N s/m 10.19 % against 9.70 % (51 against
// 50); 15 um and 7000 N s/m 0 against 0. The estimate errs on the safe side.
constexpr double kContactShareOfLoad = 0.05;

learner::Supervisor MakeSupervisor(const LearningProblem& p, std::size_t n, double G_yu_kN_per_um) {
  if (p.MultiChannel())
    throw std::invalid_argument("the rig learner runs one line-of-action channel on one mesh; this config has several "
                                "channels (learning.channels)");
  return learner::Supervisor(learner::UpdateOperators(p.learning, n, p.sampling.rate_Hz, G_yu_kN_per_um));
}

std::size_t GridSamples(const LearningProblem& p) {
  return static_cast<std::size_t>(std::lround(p.task.horizon_s * p.sampling.rate_Hz)) + 1;
}

void CheckSeries(const char* what, const std::vector<double>& v, std::size_t n) {
  if (v.size() != n)
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(v.size()) + " samples, the grid " +
                                std::to_string(n));
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(v[k])) throw std::invalid_argument(std::string(what) + "[" + std::to_string(k) + "] is not finite");
}

}  // namespace

RigSession::RigSession(const LearningProblem& problem) : RigSession(problem, *MakeSystem(problem)) {}

RigSession::RigSession(const LearningProblem& problem, const HybridSystem& system)
    : problem_(problem), n_(GridSamples(problem)), x_bias_m_(system.x_bias_m()),
      sup_(MakeSupervisor(problem, n_, system.G_yu_kN_per_um())) {
  RequireValid(problem_);
  RequireValid(CheckOneTask(problem_, "rig"));
  next_.assign(n_, 0.0);
}

TrialMetrics RigSession::MetricsOf(const RigRecord& rec, const std::optional<RigMeasures>& m,
                                   const std::vector<double>& u_kN) const {
  const GearParams g = ApplyTerms(problem_.ControlledGear(), problem_.terms);
  const double m_eq = ComputeDerived(g).equivalent_mass_kg, fs = problem_.sampling.rate_Hz;
  TrialResult r;
  Trace& t = r.trace;
  t.t_s.resize(n_);
  t.x_rel_m.resize(n_);
  t.F_mesh_N.resize(n_);
  t.I_c.resize(n_);
  for (std::size_t k = 0; k < n_; ++k) {
    t.t_s[k] = static_cast<double>(k) / fs;
    t.x_rel_m[k] = rec.dte_um[k] * 1e-6;
  }
  for (std::size_t k = 0; k < n_; ++k) {
    double F;
    if (!rec.force_kN.empty()) {
      F = rec.force_kN[k] * 1e3;
    } else {
      // the estimate: the relative motion's balance m_eq x'' = F_load + u - F_mesh, with x'' the
      // record's central second difference and F_load the config's at the task's speed
      const std::size_t c = std::clamp<std::size_t>(k, 1, n_ - 2);
      const double a = (t.x_rel_m[c + 1] - 2.0 * t.x_rel_m[c] + t.x_rel_m[c - 1]) * fs * fs;
      const double load = mesh::Load(g, problem_.task.SpeedAt(t.t_s[k]));
      F = load + u_kN[k] * 1e3 - m_eq * a;
      F = F > kContactShareOfLoad * std::fabs(load) ? F : 0.0;
    }
    t.F_mesh_N[k] = F;
    t.I_c[k] = F > 0.0 ? 1 : 0;
  }
  TrialMetrics out = ComputeMetrics(r, problem_.windows.Effective(problem_.task), problem_.sampling, 0);
  if (m) {
    out.contact_loss_pct = m->contact_loss_pct;
    out.reengagements = m->reengagements;
    out.mesh_force_peak_kN = m->mesh_force_peak_kN;
  }
  return out;
}

const RigTrial& RigSession::Report(const RigRecord& rec, const std::optional<RigMeasures>& m) {
  CheckSeries("dte_um", rec.dte_um, n_);
  if (!rec.force_kN.empty()) CheckSeries("mesh_force_kN", rec.force_kN, n_);
  RigTrial t;
  t.trial = next_trial();
  t.metrics = MetricsOf(rec, m, next_);
  t.force_measured = !rec.force_kN.empty();
  t.measures_given = m.has_value();
  t.u_exec_kN = next_;
  // the learner's feedback, as gearsim run forms it (MeasuredFeedback): y = dte_um - x_bias_um
  std::vector<double> y(n_);
  const double bias_um = x_bias_m_ * 1e6;
  for (std::size_t k = 0; k < n_; ++k) y[k] = rec.dte_um[k] - bias_um;
  const learner::TrialMeasures measures = MeasuresOf(t.metrics);
  if (t.trial == 0) {
    sup_.Start(std::move(y), measures);
  } else {
    t.decision = sup_.Report(std::move(y), measures);
  }
  trials_.push_back(std::move(t));
  next_ = sup_.Propose();
  return trials_.back();
}

std::vector<learner::Scores> RigSession::Scores() const {
  std::vector<learner::Scores> s;
  if (trials_.empty()) return s;
  const auto& o = problem_.learning;
  const auto perf0 = PerformanceOf(trials_[0].metrics);
  const auto steady = SamplesBetween(problem_.windows.Effective(problem_.task).steady_start_s, problem_.task.horizon_s,
                                     problem_.sampling, static_cast<long>(n_));
  std::vector<learner::Scores*> basis, all;
  for (std::size_t j = 1; j < trials_.size(); ++j) {
    s.push_back(learner::Score(perf0, PerformanceOf(trials_[j].metrics), o.epsilon));
    learner::InputQuality(trials_[j].u_exec_kN, sup_.operators().lowpass, static_cast<std::size_t>(steady.begin),
                          problem_.sampling.rate_Hz, &s.back());
  }
  for (std::size_t j = 1; j < trials_.size(); ++j) {
    all.push_back(&s[j - 1]);
    if (trials_[j].decision.retained) basis.push_back(&s[j - 1]);
  }
  learner::NormaliseCost(basis, all);
  return s;
}

learner::Selection RigSession::Select(const std::vector<learner::Scores>& s) const {
  std::vector<int> ids;
  std::vector<learner::Scores> cand;
  for (std::size_t j = 1; j < trials_.size(); ++j)
    if (trials_[j].decision.retained) {
      ids.push_back(static_cast<int>(j));
      cand.push_back(s[j - 1]);
    }
  return learner::Select(ids, cand, problem_.learning.selection_rms_fraction);
}

}  // namespace gearilc
