// The sweep's grid, its assignments and its items; a point against a run of the same config.

#include <catch2/catch.hpp>

#include "gearilc/experiments/sweep.hpp"
#include "gearilc/experiments/trial.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("the grid: the last axis fastest, assignments as a user types them", "[sweep]") {
  SweepSpec s;
  s.axes = {{"contact.damping_N_s_per_m", {2000, 4000}, false}, {"gear.teeth_pinion", {20, 25, 30}, true}};
  CHECK(s.Points() == 6);
  CHECK(s.Items() == 6);
  CHECK(s.ValuesAt(0) == std::vector<double>{2000, 20});
  CHECK(s.ValuesAt(4) == std::vector<double>{4000, 25});
  CHECK(s.OverridesAt(5) == std::vector<std::string>{"contact.damping_N_s_per_m=4000", "gear.teeth_pinion=30"});
  SweepSpec f;
  f.axes = {{"contact.damping_N_s_per_m", {0.1 + 0.2}, false}};
  CHECK(f.OverridesAt(0)[0] == "contact.damping_N_s_per_m=0.30000000000000004");  // reads back exactly
  f.continuation = Continuation::kBoth;
  CHECK(f.Items() == 2);
  f.continuation = Continuation::kUp;
  CHECK(f.Items() == 1);
}

TEST_CASE("a point is the trial of its config; a branch runs its points in order, up or down", "[sweep]") {
  const ProblemMaker make = [](const std::vector<std::string>& o) {
    return LoadConfig(testing::SourcePath("configs/nominal.yaml"), o);
  };
  SweepSpec s;
  s.axes = {{"contact.damping_N_s_per_m", {3000, 5000}, false}};
  const SweepItem one = RunSweepItem(make, s, 1);
  REQUIRE(one.points.size() == 1);
  const auto direct = RunTrial(make({"contact.damping_N_s_per_m=5000"}), "x", false).metrics;
  CHECK(one.points[0].metrics.dte_ac_rms_um == direct.dte_ac_rms_um);
  CHECK(one.points[0].metrics.reengagements == direct.reengagements);
  CHECK(one.points[0].dte_order_um[0] > 1.0);
  s.continuation = Continuation::kBoth;
  const SweepItem down = RunSweepItem(make, s, 1);
  REQUIRE(down.points.size() == 2);
  CHECK(down.points[0].point == 1);
  CHECK(down.points[0].branch == 2);
  CHECK(down.points[1].point == 0);
  // the first point of a branch starts from the nominal state: the same as the plain point
  CHECK(down.points[0].metrics.dte_ac_rms_um == direct.dte_ac_rms_um);
}

TEST_CASE("a continuation point starts at the previous end, at its own speed", "[sweep]") {
  const ProblemMaker make = [](const std::vector<std::string>& o) {
    return LoadConfig(testing::SourcePath("configs/nominal.yaml"), o);
  };
  SweepSpec s;
  s.axes = {{"contact.damping_N_s_per_m", {3000, 5000}, false}};
  s.continuation = Continuation::kDown;
  const SweepItem down = RunSweepItem(make, s, 0);
  REQUIRE(down.points.size() == 2);
  // the second point starts where the first ended, at its own initial speed
  const auto first = RunTrial(make({"contact.damping_N_s_per_m=5000"}), "x", false).result.trace;
  const LearningProblem c0 = make({"contact.damping_N_s_per_m=3000"});
  TrialInput in;
  in.x0 = StateVector{first.x_rel_m.back(), first.v_rel_m_per_s.back(), first.theta_avg_rad.back(),
                MakePlant(c0).InitialState()[3]};
  const auto cont = RunTrial(c0, "x", false, in).metrics;
  CHECK(down.points[1].metrics.dte_ac_rms_um == cont.dte_ac_rms_um);
  CHECK(down.points[1].metrics.mesh_force_ac_rms_kN == cont.mesh_force_ac_rms_kN);
}
