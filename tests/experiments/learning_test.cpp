// The nominal CF-ILC run against docs/model.md, with the bounds checked on the
// executed inputs themselves.

#include <catch2/catch.hpp>

#include "gearilc/experiments/learning.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("nominal CF-ILC reproduces docs/model.md's learning behaviour", "[learning]") {
  // docs/model.md: trade-off trial 5, -12.0 % DTE, -25.3 % mesh force, trial 10 rejected
  const LearningRun run = RunLearning(testing::Nominal());
  REQUIRE(run.trials.size() == 10);
  CHECK(run.selection.tradeoff == 5);
  const auto& t = run.trials[4].scores;
  CHECK(std::fabs(-t.I_dte_rms - (-12.0)) <= 1.0);
  CHECK(std::fabs(-t.I_force_rms - (-25.3)) <= 1.0);
  CHECK(run.rejected == std::vector<int>{10});
  for (int j = 1; j <= 5; ++j) CHECK(run.trials[static_cast<std::size_t>(j - 1)].decision.retained);
  // every executed input within |u| <= 0.70 kN and |du| <= 0.20 kN, on the output itself
  for (const auto& u : run.u_exec_kN) {
    REQUIRE(learner::MaxAbs(u) <= 0.70 + 1e-12);
    REQUIRE(learner::MaxIncrement(u) <= 0.20 + 1e-12);
  }
  // and on what the plant saw: F_c on the trace is 1000 u
  const auto& tr = run.results[5].trace;
  for (std::size_t k = 0; k < tr.size(); ++k) REQUIRE(tr.F_c_N[k] == Approx(1000.0 * run.u_exec_kN[5][k]));
  CHECK(run.unsafe_retained == 0);
  CHECK(run.trials[4].input_peak_kN == Approx(0.700).margin(5e-4));
  CHECK(run.trials[4].input_max_step_kN == Approx(0.174).margin(5e-4));
}

TEST_CASE("no-rollback comparator keeps the unsafe candidate and reports it", "[learning]") {
  Config c = testing::Nominal();
  c.learning.rollback = false;
  const LearningRun run = RunLearning(c);
  CHECK(run.rejected.empty());
  CHECK(run.unsafe_executed >= 1);
  CHECK(run.unsafe_retained == run.unsafe_executed);
  CHECK(run.terminal_trial == 10);
}

TEST_CASE("the measured feedback: DTE in um plus uniform noise from the trial's own stream", "[learning][noise]") {
  Trace tr;
  Observation o{};
  for (int k = 0; k < 20000; ++k) tr.Append(k * 1e-4, 160e-6 + 1e-6 * std::sin(k * 0.01), 0, 0, 0, o);
  NoiseOptions off;
  const auto clean = MeasuredFeedback(tr, 160e-6, off, 3);
  CHECK(clean[100] == Approx(std::sin(1.0)).margin(1e-9));  // (x - x_bias) in um
  NoiseOptions on{0.5, 42};
  const auto y3 = MeasuredFeedback(tr, 160e-6, on, 3), y3b = MeasuredFeedback(tr, 160e-6, on, 3);
  const auto y4 = MeasuredFeedback(tr, 160e-6, on, 4);
  CHECK(y3 == y3b);  // a function of (seed, trial) alone
  CHECK(y3 != y4);   // each trial its own stream
  double mean = 0, sq = 0, worst = 0;
  for (std::size_t k = 0; k < y3.size(); ++k) {
    const double n = y3[k] - clean[k];
    mean += n, sq += n * n, worst = std::max(worst, std::fabs(n));
  }
  mean /= y3.size();
  CHECK(worst <= 0.5);
  CHECK(std::fabs(mean) < 0.01);
  CHECK(std::sqrt(sq / y3.size()) == Approx(0.5 / std::sqrt(3.0)).epsilon(0.02));  // uniform in +-a
}

TEST_CASE("the memory rule: records past the first ten are dropped and come back bit for bit", "[learning][memory]") {
  Config c = testing::Nominal();
  c.learning.trials = kKeptRecords + 3;
  LearningRun run = RunLearning(c);
  REQUIRE(run.results.size() == static_cast<std::size_t>(kKeptRecords + 4));
  for (int j = 0; j <= c.learning.trials; ++j) {
    INFO("trial " << j);
    CHECK(run.Dropped(j) == (j > kKeptRecords));
    if (run.Dropped(j)) CHECK(run.results[static_cast<std::size_t>(j)].trace.size() == 0);
  }
  // what the learner and the selection need is all there: every trial's metrics and input
  CHECK(run.trials.size() == static_cast<std::size_t>(c.learning.trials));
  CHECK(run.u_exec_kN.size() == run.results.size());
  // restored from the executed input: the metrics computed from the restored record equal,
  // bit for bit, those the run computed from the record it dropped
  const std::vector<int> late = {kKeptRecords + 1, kKeptRecords + 3};
  RestoreRecords(c, late, &run);
  for (int j : late) {
    INFO("trial " << j);
    CHECK_FALSE(run.Dropped(j));
    const TrialResult& r = run.results[static_cast<std::size_t>(j)];
    REQUIRE(r.trace.size() == run.results[0].trace.size());
    const TrialMetrics again = ComputeMetrics(r, c.windows.Effective(c.task), c.sampling, ExcitedOrdersOf(c.gear));
    CHECK(MetricValues(again) == MetricValues(run.MetricsOf(j)));
    CHECK(r.stats.steps == run.trials[static_cast<std::size_t>(j - 1)].stats.steps);
  }
  CHECK(run.Dropped(kKeptRecords + 2));  // only the ones asked for
}

TEST_CASE("a run holds one copy of the baseline's record: results[0]", "[learning][memory]") {
  // the baseline's trace is results[0]'s alone (it was copied there, twice the memory and a
  // copy per perturbation case); its stats and events stay with the baseline; a replayed
  // run (perturb's no-rollback audit) takes the replayed run's
  Config c = testing::Nominal();
  c.learning.trials = 1;
  const LearningRun run = RunLearning(c);
  const TrialOutcome alone = RunTrial(c, "baseline", false);
  CHECK(run.baseline.result.trace.size() == 0);
  REQUIRE(run.results[0].trace.size() == alone.result.trace.size());
  CHECK(run.results[0].trace.x_rel_m == alone.result.trace.x_rel_m);
  CHECK(run.results[0].events.size() == alone.result.events.size());
  CHECK(run.baseline.result.events.size() == alone.result.events.size());
  CHECK(run.baseline.result.stats.steps == alone.result.stats.steps);
  Config nr = c;
  nr.learning.rollback = false;
  const LearningRun replayed = RunLearning(nr, false, &run);
  CHECK(replayed.results[0].trace.x_rel_m == alone.result.trace.x_rel_m);
  CHECK(replayed.baseline.result.trace.size() == 0);
}

TEST_CASE("the memory rule on the baseline: a record that does not fit is dropped and comes back bit for bit",
          "[learning][memory]") {
  // a long horizon's baseline is larger than the budget (200 s: 266 MB of 256 MiB), so a run
  // keeps no record and holds about one trial in flight; here the budget is 0 bytes. The
  // learning is the same (the learner read the baseline before it went), the sample times
  // stay, and the baseline restored is RunTrial's, bit for bit
  auto check = [](LearningProblem c, const char* what) {
    INFO(what);
    c.learning.trials = 3;
    const LearningRun kept = RunLearning(c);
    c.kept_record_bytes = 0;
    LearningRun run = RunLearning(c);
    for (int j = 0; j <= 3; ++j) {
      INFO("trial " << j);
      CHECK(run.Dropped(j));
      CHECK(run.results[static_cast<std::size_t>(j)].trace.size() == 0);
      CHECK(MetricValues(run.MetricsOf(j)) == MetricValues(kept.MetricsOf(j)));
      CHECK(run.u_exec_kN[static_cast<std::size_t>(j)] == kept.u_exec_kN[static_cast<std::size_t>(j)]);
    }
    CHECK(run.t_s == kept.results[0].trace.t_s);
    CHECK(run.selection.tradeoff == kept.selection.tradeoff);
    RestoreRecords(c, {0}, &run);
    CHECK_FALSE(run.Dropped(0));
    const TrialResult& r = run.results[0];
    const TrialResult& k = kept.results[0];
    REQUIRE(r.trace.size() == k.trace.size());
    CHECK(r.trace.x_rel_m == k.trace.x_rel_m);
    CHECK(r.trace.F_mesh_N == k.trace.F_mesh_N);
    CHECK(r.events.size() == k.events.size());
    CHECK(r.stats.steps == k.stats.steps);
    CHECK(run.Dropped(1));  // only the one asked for
  };
  check(testing::Nominal(), "the pair");
  LearningProblem varied = testing::Nominal();
  varied.variation.speed_sigma = 0.02;  // the baseline on its own varied task
  varied.variation.seed = 3;
  check(varied, "a varied task");
  check(LoadConfig(testing::SourcePath("configs/examples/two_stage_learning.yaml"), {}), "two channels");
}

TEST_CASE("a learning trial's held input costs CVODE few more steps than the uncontrolled trial", "[learning]") {
  // issue 26's second target: the split reference follows the stiffness's mesh phase, so the
  // input's kinks at the sample boundaries reach the integrator through ~1e-3 k_m x_c, not
  // through the 0.12 k_m x_c the mean stiffness leaves (there, trials 7-10 took 1.32-1.58x)
  auto worst = [](const Config& c) {
    const LearningRun run = RunLearning(c);
    const double base = static_cast<double>(run.results[0].stats.steps);
    double w = 0.0;
    for (std::size_t j = 1; j < run.results.size(); ++j)
      w = std::max(w, static_cast<double>(run.results[j].stats.steps) / base);
    return w;
  };
  Config c = testing::Nominal();
  CHECK(worst(c) <= 1.15);
  c.numerics.split_follows_stiffness = false;
  CHECK(worst(c) > 1.3);
}
