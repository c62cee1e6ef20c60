// Learning on a task that varies from trial to trial (task.variation) and in the angle domain
// (learning.domain: angle): each trial's task is drawn from its own stream, on the grid and in
// order, with the spread asked for; the angle maps reproduce a linear function and are the
// identity on equal angles, so on the repeated task the angle domain is the time domain bit
// for bit; on a varied task the angle-domain input follows the mesh and keeps its force
// reduction against the trial's own task uncontrolled, where the time-domain input (arriving
// at the wrong mesh phase) loses it; a varied trial's dropped record comes back bit for bit.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "gearilc/config/error.hpp"
#include "gearilc/experiments/learning.hpp"
#include "test_support.hpp"

using namespace gearilc;

namespace {

LearningProblem Varied(double sigma, LearningDomain domain, int trials) {
  LearningProblem p = testing::Nominal();
  p.variation.speed_sigma = sigma;
  p.variation.seed = 3;
  p.domain = domain;
  p.learning.trials = trials;
  return p;
}

// the reduction of the trade-off trial's force AC RMS against its own task without an input
double OwnForceReduction(const LearningRun& run) {
  const auto& t = run.trials[static_cast<std::size_t>(run.selection.tradeoff - 1)];
  REQUIRE(t.uncontrolled);
  return 100.0 * (1.0 - t.metrics.mesh_force_ac_rms_kN / t.uncontrolled->mesh_force_ac_rms_kN);
}

}  // namespace

TEST_CASE("each trial draws its own task, on the grid and in order", "[angle_domain]") {
  LearningProblem p = testing::Nominal();
  const Task same = TrialTask(p, 4);
  CHECK(same.high_speed_rad_per_s == p.task.high_speed_rad_per_s);
  CHECK(same.accel_end_s == p.task.accel_end_s);
  p.variation.speed_sigma = 0.02;
  p.variation.seed = 7;
  CHECK(TrialTask(p, 3).high_speed_rad_per_s == TrialTask(p, 3).high_speed_rad_per_s);
  CHECK(TrialTask(p, 3).high_speed_rad_per_s != TrialTask(p, 4).high_speed_rad_per_s);
  double s1 = 0, s2 = 0;
  const int n = 400;
  for (int j = 0; j < n; ++j) {
    const Task t = TrialTask(p, j);
    const double f = t.high_speed_rad_per_s / p.task.high_speed_rad_per_s - 1.0;
    s1 += f;
    s2 += f * f;
    for (double ts : {t.accel_end_s, t.brake_end_s}) CHECK(std::fabs(ts * 1e4 - std::round(ts * 1e4)) < 1e-6);
    CHECK(t.accel_end_s < t.brake_end_s);
    CHECK(t.brake_end_s <= t.horizon_s);
    CHECK(t.low_speed_rad_per_s != p.task.low_speed_rad_per_s);
  }
  const double sd = std::sqrt(s2 / n - (s1 / n) * (s1 / n));
  CHECK(sd == Approx(0.02).epsilon(0.1));  // the standard error of 400 draws is 3.5 %
  CHECK(std::fabs(s1 / n) < 0.004);
}

TEST_CASE("the angle maps: linear in the angle, held past the ends, the identity on equal angles", "[angle_domain]") {
  const std::vector<double> a = {0.0, 0.5, 0.7, 2.0, 3.5};
  std::vector<double> v;
  for (double x : a) v.push_back(3.0 * x + 1.0);
  const std::vector<double> at = {-1.0, 0.1, 0.5, 0.69, 1.9, 3.4, 9.0};
  const auto r = ResampleByAngle(v, a, at);
  CHECK(r[0] == 1.0);
  CHECK(r[6] == 3.0 * 3.5 + 1.0);
  for (std::size_t k = 1; k < 6; ++k) CHECK(r[k] == Approx(3.0 * at[k] + 1.0).margin(1e-12));
  CHECK(ResampleByAngle(v, a, a) == v);
}

TEST_CASE("on the repeated task the angle domain is the time domain, bit for bit", "[angle_domain]") {
  // all ten trials: the late ones ride the bounds, where the increment clip would act
  const LearningRun time = RunLearning(Varied(0.0, LearningDomain::kTime, 10));
  const LearningRun angle = RunLearning(Varied(0.0, LearningDomain::kAngle, 10));
  REQUIRE(angle.trials.size() == 10);
  for (std::size_t j = 0; j < angle.u_exec_kN.size(); ++j) {
    const auto& a = angle.u_exec_kN[j];
    const auto& b = time.u_exec_kN[j];
    REQUIRE(a.size() == b.size());
    CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);  // the bits, signed zeros too
  }
  for (std::size_t j = 0; j < 10; ++j) {
    CHECK(angle.trials[j].decision.retained == time.trials[j].decision.retained);
    CHECK(angle.trials[j].metrics.mesh_force_ac_rms_kN == time.trials[j].metrics.mesh_force_ac_rms_kN);
    CHECK(angle.trials[j].metrics.dte_p2p_um == time.trials[j].metrics.dte_p2p_um);
  }
}

TEST_CASE("the stage times vary and braking keeps its length", "[angle_domain]") {
  LearningProblem p = testing::Nominal();
  p.variation.speed_sigma = 0.2;  // the key's largest
  int moved = 0;
  for (int j = 0; j < 200; ++j) {
    const Task t = TrialTask(p, j);
    moved += t.accel_end_s != p.task.accel_end_s;
    CHECK(t.brake_end_s - t.accel_end_s >= 0.5 * (p.task.brake_end_s - p.task.accel_end_s) - 1e-4);
    CHECK(!t.Check());
  }
  CHECK(moved > 190);
}

TEST_CASE("a trial's uncontrolled twin is its own task without an input", "[angle_domain]") {
  const LearningProblem p = Varied(0.02, LearningDomain::kAngle, 2);
  const LearningRun run = RunLearning(p);
  for (int j = 1; j <= 2; ++j) {
    TrialProblem own = p;
    own.task = TrialTask(p, j);
    const TrialOutcome twin = RunTrial(own, "twin", false);
    const auto& t = run.trials[static_cast<std::size_t>(j - 1)];
    REQUIRE(t.uncontrolled);
    CHECK(t.uncontrolled->mesh_force_ac_rms_kN == twin.metrics.mesh_force_ac_rms_kN);
    CHECK(t.task->high_speed_rad_per_s == own.task.high_speed_rad_per_s);
  }
  // and the baseline ran trial 0's task
  TrialProblem zero = p;
  zero.task = TrialTask(p, 0);
  CHECK(run.baseline.metrics.mesh_force_ac_rms_kN == RunTrial(zero, "zero", false).metrics.mesh_force_ac_rms_kN);
}

TEST_CASE("on a varied task the angle-domain input follows the mesh", "[angle_domain]") {
  // docs/angle-domain.md: at 2 % the angle domain keeps 98 % of its 25.3 % reduction, the time
  // domain 0.1 %; six trials reach the angle domain's fifth, its best nominally
  const LearningRun angle = RunLearning(Varied(0.02, LearningDomain::kAngle, 6));
  const LearningRun time = RunLearning(Varied(0.02, LearningDomain::kTime, 6));
  CHECK(OwnForceReduction(angle) > 15.0);
  CHECK(OwnForceReduction(time) < 8.0);
  // each trial ran its own task, and the executed input stayed within its bounds
  CHECK(angle.trials[0].task->high_speed_rad_per_s != angle.trials[1].task->high_speed_rad_per_s);
  for (const auto& u : angle.u_exec_kN) {
    CHECK(learner::MaxAbs(u) <= 0.70 + 1e-12);
    CHECK(learner::MaxIncrement(u) <= 0.20 + 1e-12);
  }
}

TEST_CASE("a varied trial's dropped record comes back bit for bit", "[angle_domain][memory]") {
  const LearningProblem p = Varied(0.02, LearningDomain::kAngle, 11);
  LearningRun run = RunLearning(p);
  REQUIRE(run.Dropped(11));
  RestoreRecords(p, {11}, &run);
  REQUIRE(run.results[11].trace.size() == 20001);
  // the restored record is the trial's, on its own task: its metrics again, bit for bit
  LearningProblem with_task = p;
  with_task.task = *run.trials[10].task;
  CHECK(MetricsOf(run.results[11], with_task).mesh_force_ac_rms_kN == run.trials[10].metrics.mesh_force_ac_rms_kN);
  CHECK(MetricsOf(run.results[11], with_task).dte_ac_rms_um == run.trials[10].metrics.dte_ac_rms_um);
}

TEST_CASE("what the angle domain and the variation refuse", "[angle_domain]") {
  LearningProblem p = Varied(0.0, LearningDomain::kAngle, 2);
  p.task.low_speed_rad_per_s = 0.0;
  REQUIRE(p.Check());
  CHECK(p.Check()->key == "learning.domain");
  LearningProblem neg = Varied(0.0, LearningDomain::kAngle, 2);  // a table that starts backwards
  neg.task.profile = SpeedProfile::kTable;
  neg.task.table = {{0.0, -60.0}, {0.4, 60.0}, {2.0, 60.0}};
  REQUIRE(neg.Check());
  CHECK(neg.Check()->key == "learning.domain");
  LearningProblem t = Varied(0.02, LearningDomain::kTime, 2);
  t.task.profile = SpeedProfile::kTable;
  t.task.table = {{0.0, 10.0}, {2.0, 10.0}};
  REQUIRE(t.Check());
  CHECK(t.Check()->key == "task.variation.speed_sigma");
  try {
    LoadConfig(testing::SourcePath("configs/examples/two_stage_learning.yaml"), {"learning.domain=angle"});
    FAIL("several channels were angle-indexed");
  } catch (const ConfigError& e) {
    CHECK(std::string(e.what()).find("learning.domain") != std::string::npos);
  }
}

TEST_CASE("the angles a slower trial never reached teach the learner nothing", "[angle_domain]") {
  // a seed whose baseline and trial 1 end (2 s) short of the nominal task's angle at 1.6 s,
  // inside the learning window, and whose trial 2 goes past them: the learner saw no error
  // past their last angles, so trial 2's input there is 0, not a held DTE sample's push
  LearningProblem p = Varied(0.2, LearningDomain::kAngle, 2);
  const std::size_t n = 20001;
  const auto ref = TaskAngles(p.task, p.sampling, n);
  // (the baseline teaches trial 1's input, trial 1 trial 2's: both must stop short)
  double reach = 0;
  for (std::uint64_t seed = 1; seed < 2000; ++seed) {
    p.variation.seed = seed;
    reach = std::max(TaskAngles(TrialTask(p, 0), p.sampling, n).back(), TaskAngles(TrialTask(p, 1), p.sampling, n).back());
    if (reach + 1.0 < ref[16000] && TaskAngles(TrialTask(p, 2), p.sampling, n).back() > reach + 1.0) break;
  }
  REQUIRE(reach + 1.0 < ref[16000]);
  const LearningRun run = RunLearning(p);
  // trial 2's executed input at its own angles beyond both reaches and inside the window
  const auto theta2 = TaskAngles(TrialTask(p, 2), p.sampling, n);
  double beyond = 0, inside = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / p.sampling.rate_Hz;
    if (t > p.learning.window_end_s - p.learning.window_ramp_s) continue;
    const double u = std::fabs(run.u_exec_kN[2][k]);
    if (theta2[k] > reach + 0.5) beyond = std::max(beyond, u);
    else inside = std::max(inside, u);
  }
  INFO("max |u| of trial 2: " << inside << " kN where trial 1 reached, " << beyond << " kN beyond");
  CHECK(inside > 0.01);
  CHECK(beyond < 0.1 * inside);
}
