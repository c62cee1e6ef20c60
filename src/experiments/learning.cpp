#include "gearilc/experiments/learning.hpp"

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

namespace {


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

// the bytes a trial's record holds: every sampled signal and the events
std::size_t RecordBytes(const TrialResult& r) {
  constexpr std::size_t kSignals = 20;  // the trace's vectors, doubles and ints alike rounded up
  return r.trace.size() * kSignals * sizeof(double) + r.events.size() * sizeof(Event);
}

}  // namespace

TrialResult SimulateRecord(const TrialProblem& problem, const std::vector<double>& u_exec_kN) {
  TrialInput in;
  in.u_kN = u_exec_kN;
  return SimulateWithChannel(*MakeSystem(problem), problem.sampling, problem.numerics, problem.control, in);
}

void RestoreRecords(const LearningProblem& problem, const std::vector<int>& trials, LearningRun* run) {
  for (int j : trials) {
    if (j <= 0 || !run->Dropped(j)) continue;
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
  const bool keep = budget->kept < kKeptRecords && budget->bytes + bytes <= kKeptRecordBytes;
  if (keep) {
    ++budget->kept;
    budget->bytes += bytes;
  } else {
    TrialResult light;
    light.stats = r.stats;
    r = std::move(light);
  }
  run->results.push_back(std::move(r));
  run->dropped.push_back(!keep);
  run->trials.push_back(std::move(lt));
}

LearningRun RunLearning(const LearningProblem& problem, bool check, const LearningRun* replay) {
  RequireValid(problem);
  if (problem.MultiChannel()) return RunMultiChannelLearning(problem, check);  // (a replay is not reused there)
  const auto plant = MakeSystem(problem);
  const auto& o = problem.learning;
  const std::size_t n = static_cast<std::size_t>(std::lround(problem.task.horizon_s * problem.sampling.rate_Hz)) + 1;
  LearningRun run;
  run.rollback = o.rollback;

  // trial 0: the same-initial-condition baseline
  run.baseline = replay ? replay->baseline : RunTrial(problem, "baseline", check);
  std::size_t replay_upto = 0;
  if (replay) {
    replay_upto = replay->trials.size();
    if (!replay->rejected.empty()) replay_upto = static_cast<std::size_t>(replay->rejected.front());
  }
  const double x_bias = plant->x_bias_m();
  run.u_exec_kN.reserve(static_cast<std::size_t>(o.trials) + 1);
  run.results.reserve(static_cast<std::size_t>(o.trials) + 1);
  run.u_exec_kN.push_back(std::vector<double>(n, 0.0));
  run.results.push_back(run.baseline.result);
  run.dropped.push_back(false);
  if (o.trials == 0) return run;  // the baseline alone: no learner to build (its low-pass is an FFT design)
  learner::Supervisor sup(learner::UpdateOperators(o, n, problem.sampling.rate_Hz, plant->G_yu_kN_per_um()));
  sup.Start(MeasuredFeedback(run.baseline.result.trace, x_bias, problem.noise, 0), MeasuresOf(run.baseline.metrics));
  RecordBudget budget;

  // trials 1 .. J: propose, execute, judge
  for (int j = 1; j <= o.trials; ++j) {
    TrialInput in;
    in.u_kN = sup.Propose();
    LearningTrial lt;
    lt.trial = j;
    const auto ju = static_cast<std::size_t>(j);
    const bool replayed = ju <= replay_upto && !replay->Dropped(j) && replay->u_exec_kN[ju] == in.u_kN;
    TrialResult r = replayed ? replay->results[ju] : SimulateWithChannel(*plant, problem.sampling, problem.numerics, problem.control, in);
    lt.metrics = MetricsOf(r, problem);
    lt.stats = r.stats;
    lt.input_peak_kN = learner::MaxAbs(in.u_kN);
    lt.input_max_step_kN = learner::MaxIncrement(in.u_kN);
    lt.bounds_ok = lt.input_peak_kN <= std::max(-o.u_min_kN, o.u_max_kN) + 1e-12 &&
                   lt.input_max_step_kN <= o.du_max_kN + 1e-12;
    lt.decision = sup.Report(MeasuredFeedback(r.trace, x_bias, problem.noise, j), MeasuresOf(lt.metrics));
    if (check) {
      const TrialResult rt = SimulateTightened(*plant, problem, in);
      lt.check = CompareMetrics(lt.metrics, MetricsOf(rt, problem), problem.check);
    }
    run.u_exec_kN.push_back(std::move(in.u_kN));
    const std::size_t bytes = RecordBytes(r);
    RecordJudgedTrial(std::move(lt), std::move(r), bytes, &budget, &run);
  }

  ScoreAndSelect(problem, sup.operators().lowpass, &run);
  return run;
}

}  // namespace gearilc
