#include "gearilc/experiments/compare.hpp"


#include <cmath>

#include "gearilc/experiments/pid.hpp"

namespace gearilc {

namespace {

double MaxSpeedDeviation(const Trace& tr, const Task& task) {
  double m = 0;
  for (std::size_t k = 0; k < tr.size(); ++k)
    m = std::max(m, std::fabs(tr.omega_avg_rad_per_s[k] - task.SpeedAt(tr.t_s[k])));
  return m;
}

}  // namespace

CompareResult RunCompare(const LearningProblem& problem, const CompareOptions& o) {
  RequireValid(problem);
  RequireValid(o.Check());
  RequireValid(CheckOneTask(problem, "compare"));
  CompareResult out;
  const double x_bias = MakeSystem(problem)->x_bias_m();

  // CF-ILC first: its baseline is the no-control row
  out.learning = RunLearning(problem);
  // the baseline with its record (a learning run holds the trace once, in results[0])
  RestoreRecords(problem, {0}, &out.learning);  // a record the memory rule dropped
  TrialOutcome none = out.learning.baseline;
  none.result = out.learning.results[0];
  const auto& m0 = none.metrics;
  auto suppression = [&](ControllerOutcome* c) {
    c->dte_suppression_pct = learner::Improvement(m0.dte_ac_rms_um, c->trial.metrics.dte_ac_rms_um, 1e-12);
    c->force_suppression_pct =
        learner::Improvement(m0.mesh_force_ac_rms_kN, c->trial.metrics.mesh_force_ac_rms_kN, 1e-12);
    c->max_speed_deviation_rad_per_s = MaxSpeedDeviation(c->trial.result.trace, problem.task);
  };

  ControllerOutcome nc{"no_control", "No control", none};
  suppression(&nc);
  out.rows.push_back(nc);

  // the two PIDs act on DTE feedback through the mean-speed channel
  const SpeedPid::Form forms[] = {SpeedPid::Form::kPositional, SpeedPid::Form::kIncremental};
  const PidGains gains[] = {{o.pid_kp, o.pid_ki, o.pid_kd}, {o.ipid_kp, o.ipid_ki, o.ipid_kd}};
  const char* keys[] = {"pid", "incremental_pid"};
  const char* labels[] = {"Traditional PID", "Incremental PID"};
  for (int i = 0; i < 2; ++i) {
    SpeedPid pid(forms[i], gains[i], o.accel_bound_rad_per_s2, x_bias, problem.sampling.rate_Hz);
    TrialInput in;
    in.controller = &pid;
    ControllerOutcome c{keys[i], labels[i], RunTrial(problem, keys[i], false, in)};
    suppression(&c);
    c.peak_ratio = pid.peak_accel() / pid.bound();
    out.rows.push_back(std::move(c));
  }

  // CF-ILC: the trade-off representative
  const int sel = out.learning.selection.tradeoff;
  ControllerOutcome cf{"cf_ilc", "CF-ILC (trade-off trial " + std::to_string(sel) + ")", none};
  cf.trial.name = "cf_ilc";
  RestoreRecords(problem, {sel}, &out.learning);  // a record the memory rule dropped
  cf.trial.result = out.learning.results[static_cast<std::size_t>(sel)];
  cf.trial.metrics = out.learning.MetricsOf(sel);
  suppression(&cf);
  const double u_bound = std::max(problem.learning.u_max_kN, -problem.learning.u_min_kN);
  cf.peak_ratio = learner::MaxAbs(out.learning.u_exec_kN[static_cast<std::size_t>(sel)]) / u_bound;
  out.rows.push_back(std::move(cf));
  return out;
}

}  // namespace gearilc
