#include "gearilc/experiments/learning.hpp"

#include <algorithm>
#include <cmath>

#include "gearilc/config/error.hpp"
#include "gearilc/experiments/control.hpp"
#include "gearilc/experiments/multichannel.hpp"

#include "gearilc/experiments/random.hpp"

namespace gearilc {

learner::Performance PerformanceOf(const TrialMetrics& m) {
  return {m.dte_ac_rms_um, m.mesh_force_ac_rms_kN, m.dte_p2p_um, m.mesh_force_p2p_kN};
}

learner::TrialMeasures MeasuresOf(const TrialMetrics& m) {
  return {m.contact_loss_pct, m.reengagements, m.mesh_force_peak_kN};
}

// DTE feedback y_j = dte_um - x_bias_um (the DTE in um as trace.h5 holds it and a rig reports
// it, less the bias in um: a rig replaying a trial's dte_um forms the same y bit for bit),
// plus white noise uniform in +-noise_um
std::vector<double> MeasuredFeedback(const Trace& tr, double x_bias_m, const NoiseOptions& o, int trial) {
  std::vector<double> y(tr.size());
  Random rng(o.seed, static_cast<std::uint64_t>(trial));
  const double bias_um = x_bias_m * 1e6;
  for (std::size_t k = 0; k < y.size(); ++k) {
    y[k] = tr.x_rel_m[k] * 1e6 - bias_um;
    if (o.amplitude_um > 0.0) y[k] += o.amplitude_um * (2.0 * rng.Uniform() - 1.0);
  }
  return y;
}

Task TrialTask(const LearningProblem& problem, int trial) {
  Task t = problem.task;
  const TaskVariation& v = problem.variation;
  if (!v.on()) return t;
  // a stream of its own: the measurement noise draws from (noise.seed, j), and both seeds default to 1
  Random rng(v.seed ^ 0x5441534B56415259ULL, static_cast<std::uint64_t>(trial));
  // a factor 1 + sigma N(0, 1), within four sigma (and never below a half)
  auto factor = [&] {
    const double n = std::clamp(rng.Normal(), -4.0, 4.0);
    return std::max(0.5, 1.0 + v.speed_sigma * n);
  };
  const double fs = problem.sampling.rate_Hz;
  auto on_grid = [&](double t_s) { return std::round(t_s * fs) / fs; };
  if (t.profile == SpeedProfile::kThreeStage) {
    t.high_speed_rad_per_s *= factor();
    t.low_speed_rad_per_s *= factor();
    // the stages' durations scaled (so braking never collapses), the times on the grid and
    // within the horizon
    const double t1 = t.accel_end_s, braking = t.brake_end_s - t.accel_end_s;
    t.accel_end_s = std::min(on_grid(t1 * factor()), t.horizon_s);
    t.brake_end_s = std::min(on_grid(t.accel_end_s + braking * factor()), t.horizon_s);
  } else if (t.profile == SpeedProfile::kConstant) {
    t.speed_rad_per_s *= factor();
  }
  // a draw that is not a valid task is refused, naming the trial
  if (const auto bad = t.Check())
    throw ConfigError("task.variation.speed_sigma: trial " + std::to_string(trial) + "'s task is not valid (" +
                      bad->key + ": " + bad->message + "): take a smaller variation");
  return t;
}

std::vector<double> TaskAngles(const Task& task, const Sampling& sampling, std::size_t n) {
  std::vector<double> theta(n);
  for (std::size_t k = 0; k < n; ++k) theta[k] = task.AngleAt(static_cast<double>(k) / sampling.rate_Hz);
  return theta;
}

std::vector<double> ResampleByAngle(const std::vector<double>& values, const std::vector<double>& angles,
                                    const std::vector<double>& at) {
  std::vector<double> out(at.size());
  std::size_t i = 0;  // angles[i] <= a < angles[i + 1], walked forward (both increase)
  for (std::size_t k = 0; k < at.size(); ++k) {
    const double a = at[k];
    if (a <= angles.front()) {
      out[k] = values.front();
      continue;
    }
    if (a >= angles.back()) {
      out[k] = values.back();
      continue;
    }
    if (angles[i] > a) i = 0;  // a query that went back (never for increasing `at`)
    while (i + 1 < angles.size() && angles[i + 1] <= a) ++i;
    const double w = (a - angles[i]) / (angles[i + 1] - angles[i]);
    out[k] = w == 0.0 ? values[i] : values[i] + w * (values[i + 1] - values[i]);  // (an angle of the grid: its value, -0 kept)
  }
  return out;
}

namespace {

// the learner's angle-indexed input as trial j executes it: at each time sample the value at
// the trial's angle, its increments kept within du_max (a faster trial crosses more angle per
// sample than the nominal one the learner's projection bounded)
std::vector<double> InputAtTrialAngles(const std::vector<double>& u_angle, const std::vector<double>& theta_ref,
                                       const std::vector<double>& theta_trial, double du_max_kN) {
  std::vector<double> u = ResampleByAngle(u_angle, theta_ref, theta_trial);
  for (std::size_t k = 1; k < u.size(); ++k)
    if (std::fabs(u[k] - u[k - 1]) > du_max_kN) u[k] = u[k - 1] + std::copysign(du_max_kN, u[k] - u[k - 1]);
  return u;
}


// scores against the baseline; the input cost is normalised over the retained trials,
// then the representatives are picked among them
void ScoreAndSelect(const LearningProblem& problem, const learner::LowPass& lp, LearningRun* run_out) {
  LearningRun& run = *run_out;
  const auto& o = problem.learning;
  const auto perf0 = PerformanceOf(run.baseline.metrics);
  const auto steady = SamplesBetween(problem.windows.Effective(problem.task).steady_start_s, problem.task.horizon_s, problem.sampling,
                                     static_cast<long>(run.u_exec_kN[0].size()));
  std::vector<learner::Scores*> candidates, all;
  std::vector<int> ids;
  for (auto& t : run.trials) {
    t.scores = learner::Score(perf0, PerformanceOf(t.metrics), o.epsilon);
    learner::InputQuality(run.u_exec_kN[static_cast<std::size_t>(t.trial)], lp,
                          static_cast<std::size_t>(steady.begin), problem.sampling.rate_Hz, &t.scores);
    all.push_back(&t.scores);
    if (t.decision.retained) candidates.push_back(&t.scores), ids.push_back(t.trial);
  }
  learner::NormaliseCost(candidates, all);
  std::vector<learner::Scores> cand_scores;
  for (auto* s : candidates) cand_scores.push_back(*s);
  run.selection = learner::Select(ids, cand_scores, o.selection_rms_fraction);
}

}  // namespace

std::size_t RecordBytes(const TrialResult& r) {
  // the trace's vectors, doubles and ints alike rounded up: 20 of the pair, and a drivetrain's
  // per mesh, body and shaft
  const std::size_t signals = 20 + 12 * r.trace.meshes.size() + 4 * r.trace.bodies.size() + r.trace.shafts.size();
  return r.trace.size() * signals * sizeof(double) + r.events.size() * sizeof(Event);
}

TrialResult SimulateRecord(const TrialProblem& problem, const std::vector<double>& u_exec_kN) {
  TrialInput in;
  in.u_kN = u_exec_kN;
  return SimulateWithChannel(*MakeSystem(problem), problem.sampling, problem.numerics, problem.control, in);
}

void RestoreRecords(const LearningProblem& problem, const std::vector<int>& trials, LearningRun* run) {
  for (int j : trials) {
    if (j < 0 || !run->Dropped(j)) continue;
    run->results[static_cast<std::size_t>(j)] = SimulateRecord(problem, *run, j);
    run->dropped[static_cast<std::size_t>(j)] = false;
  }
}

void RecordJudgedTrial(LearningTrial lt, TrialResult r, std::size_t bytes, RecordBudget* budget, LearningRun* run) {
  const int j = lt.trial;
  if (!lt.decision.safe) ++run->unsafe_executed;
  if (!lt.decision.safe && lt.decision.retained) ++run->unsafe_retained;
  if (!lt.decision.retained) run->rejected.push_back(j);
  else run->terminal_trial = j;
  // the memory rule: the record is kept while the kept ones fit, else dropped now it is judged
  const bool keep = budget->kept < kKeptRecords && budget->bytes + bytes <= budget->limit_bytes;
  if (keep) {
    ++budget->kept;
    budget->bytes += bytes;
  }
  run->results.push_back(std::move(r));
  run->dropped.push_back(false);
  if (!keep) DropRecord(static_cast<int>(run->results.size()) - 1, run);
  run->trials.push_back(std::move(lt));
}

void KeepBaselineRecord(const LearningProblem& problem, LearningRun* run, const LearningRun* replay) {
  // the record moves to results[0]; the baseline keeps the rest (a replay's is its results[0])
  TrialResult& r = run->results.emplace_back();
  if (replay && replay->Dropped(0)) r.trace = SimulateRecord(problem, *replay, 0).trace;
  else if (replay) r.trace = replay->results[0].trace;
  else r.trace = std::move(run->baseline.result.trace);
  run->baseline.result.trace = Trace{};
  r.events = run->baseline.result.events;
  r.stats = run->baseline.result.stats;
  r.final_state = run->baseline.result.final_state;
  run->t_s = r.trace.t_s;
  run->dropped.push_back(false);
}

void JudgeBaselineRecord(RecordBudget* budget, LearningRun* run) {
  const std::size_t bytes = RecordBytes(run->results[0]);
  if (budget->bytes + bytes <= budget->limit_bytes) {
    budget->bytes += bytes;
    return;
  }
  DropRecord(0, run);
}

void DropRecord(int j, LearningRun* run) {
  TrialResult& r = run->results[static_cast<std::size_t>(j)];
  TrialResult light;
  light.stats = r.stats;
  r = std::move(light);
  run->dropped[static_cast<std::size_t>(j)] = true;
}

LearningRun RunLearning(const LearningProblem& problem, bool check, const LearningRun* replay) {
  RequireValid(problem);
  if (problem.MultiChannel()) return RunMultiChannelLearning(problem, check);  // (a replay is not reused there)
  const auto plant = MakeSystem(problem);
  const auto& o = problem.learning;
  const std::size_t n = static_cast<std::size_t>(std::lround(problem.task.horizon_s * problem.sampling.rate_Hz)) + 1;
  LearningRun run;
  run.rollback = o.rollback;

  // a varied task: each trial's own problem; the angle domain: the nominal task's angles
  const bool varied = problem.variation.on(), angle = problem.domain == LearningDomain::kAngle;
  auto problem_of = [&](int j) {
    TrialProblem p = problem;
    p.task = TrialTask(problem, j);
    return p;
  };
  const std::vector<double> theta_ref = angle ? TaskAngles(problem.task, problem.sampling, n) : std::vector<double>{};

  // trial 0: the same-initial-condition baseline (on its own task when the task varies)
  const TrialProblem p0 = varied ? problem_of(0) : TrialProblem(problem);
  // (not `replay ? replay->baseline : RunTrial(...)`: the conditional's type is a const
  // prvalue then, and the assignment copies the whole trace instead of moving it)
  if (replay) run.baseline = replay->baseline;
  else run.baseline = RunTrial(p0, "baseline", check);
  std::size_t replay_upto = 0;
  if (replay) {
    replay_upto = replay->trials.size();
    if (!replay->rejected.empty()) replay_upto = static_cast<std::size_t>(replay->rejected.front());
  }
  const double x_bias = plant->x_bias_m();
  run.u_exec_kN.reserve(static_cast<std::size_t>(o.trials) + 1);
  run.results.reserve(static_cast<std::size_t>(o.trials) + 1);
  run.u_exec_kN.push_back(std::vector<double>(n, 0.0));
  KeepBaselineRecord(problem, &run, replay);
  if (o.trials == 0) return run;  // the baseline alone: no learner to build (its low-pass is an FFT design)
  learner::Supervisor sup(learner::UpdateOperators(o, n, problem.sampling.rate_Hz, plant->G_yu_kN_per_um()));
  // the feedback as the learner sees it: on the grid, or, from the trial's angles theta, on
  // the nominal task's (a trial slower than the nominal one never reaches the last nominal
  // angles: no error there, so the learner does not learn from a held value)
  auto feedback = [&](const Trace& trace, double bias, int j, const std::vector<double>& theta) {
    std::vector<double> y = MeasuredFeedback(trace, bias, problem.noise, j);
    if (!angle) return y;
    std::vector<double> r = ResampleByAngle(y, theta, theta_ref);
    for (std::size_t k = 0; k < n; ++k)
      if (theta_ref[k] > theta.back()) r[k] = 0.0;
    return r;
  };
  sup.Start(feedback(run.results[0].trace, varied ? MakeSystem(p0)->x_bias_m() : x_bias, 0,
                     angle ? TaskAngles(p0.task, problem.sampling, n) : std::vector<double>{}),
            MeasuresOf(run.baseline.metrics));
  RecordBudget budget{problem.kept_record_bytes};
  JudgeBaselineRecord(&budget, &run);  // the learner has read it

  // trials 1 .. J: propose, execute, judge
  for (int j = 1; j <= o.trials; ++j) {
    // a varied task: this trial's problem and plant (else the run's)
    const TrialProblem pj = varied ? problem_of(j) : TrialProblem{};
    const TrialProblem& tp = varied ? pj : problem;
    const std::unique_ptr<const HybridSystem> plant_j = varied ? MakeSystem(tp) : nullptr;
    const HybridSystem& pl = varied ? *plant_j : *plant;
    TrialInput in;
    in.u_kN = sup.Propose();
    // the angle domain: the learner's input at this trial's angles
    const std::vector<double> theta = angle ? TaskAngles(tp.task, problem.sampling, n) : std::vector<double>{};
    if (angle) in.u_kN = InputAtTrialAngles(in.u_kN, theta_ref, theta, o.du_max_kN);
    LearningTrial lt;
    lt.trial = j;
    const auto ju = static_cast<std::size_t>(j);
    const bool replayed = ju <= replay_upto && !replay->Dropped(j) && replay->u_exec_kN[ju] == in.u_kN;
    TrialResult r = replayed ? replay->results[ju] : SimulateWithChannel(pl, problem.sampling, problem.numerics, problem.control, in);
    lt.metrics = MetricsOf(r, tp);
    lt.stats = r.stats;
    lt.input_peak_kN = learner::MaxAbs(in.u_kN);
    lt.input_max_step_kN = learner::MaxIncrement(in.u_kN);
    lt.bounds_ok = lt.input_peak_kN <= std::max(-o.u_min_kN, o.u_max_kN) + 1e-12 &&
                   lt.input_max_step_kN <= o.du_max_kN + 1e-12;
    lt.decision = sup.Report(feedback(r.trace, pl.x_bias_m(), j, theta), MeasuresOf(lt.metrics));
    if (check) {
      const TrialResult rt = SimulateTightened(pl, tp, in);
      lt.check = CompareMetrics(lt.metrics, MetricsOf(rt, tp), problem.check);
    }
    if (varied) {
      // the same task without an input: what this trial's input is judged against
      lt.task = tp.task;
      lt.uncontrolled = MetricsOf(SimulateWithChannel(pl, problem.sampling, problem.numerics, problem.control, {}), tp);
    }
    run.u_exec_kN.push_back(std::move(in.u_kN));
    const std::size_t bytes = RecordBytes(r);
    RecordJudgedTrial(std::move(lt), std::move(r), bytes, &budget, &run);
  }

  ScoreAndSelect(problem, sup.operators().lowpass, &run);
  return run;
}

}  // namespace gearilc
