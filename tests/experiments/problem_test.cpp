// A problem's own check holds what relates its parts; a Config is a learning problem plus the
// options of the experiments and writers, and its Check adds every key's range.
#include <catch2/catch.hpp>

#include "gearilc/io/config.hpp"
#include "gearilc/experiments/problem.hpp"
#include "gearilc/experiments/trial.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("problem: the nominal config's problems pass their checks", "[problem]") {
  const Config c = testing::Nominal();
  CHECK_FALSE(static_cast<const TrialProblem&>(c).Check().has_value());
  CHECK_FALSE(static_cast<const LearningProblem&>(c).Check().has_value());
  CHECK_FALSE(c.Check().has_value());
}

TEST_CASE("problem: a trial problem names what relates its parts", "[problem]") {
  TrialProblem p = testing::Nominal();
  p.windows.mid_end_s = 2.0 * p.task.horizon_s;  // a metric window past the horizon
  const auto bad = p.Check();
  REQUIRE(bad.has_value());
  CHECK(bad->key.rfind("windows.", 0) == 0);
  CHECK_THROWS_AS(RequireValid(p), ConfigError);
  CHECK_THROWS_AS(RunTrial(p, "t", false), ConfigError);
}

TEST_CASE("problem: a learning window holding no sample is the learning problem's, not the trial's", "[problem]") {
  LearningProblem p = testing::Nominal();
  p.learning.trials = 2;
  p.learning.window_start_s = p.task.horizon_s + 1.0;
  p.learning.window_end_s = p.task.horizon_s + 2.0;
  CHECK_FALSE(static_cast<const TrialProblem&>(p).Check().has_value());
  const auto bad = p.Check();
  REQUIRE(bad.has_value());
  CHECK(bad->key == "learning.window_start_s");
  // --trials 0 is a baseline study: the window does not matter
  p.learning.trials = 0;
  CHECK_FALSE(p.Check().has_value());
}

TEST_CASE("problem: a drivetrain mesh's model check names the mesh's own path", "[problem]") {
  TrialProblem p = testing::SmallDrivetrain();
  REQUIRE_FALSE(p.Check().has_value());
  p.drivetrain.meshes.at(1).params.stiffness_model = StiffnessModel::kTable;  // no table read
  const auto bad = p.Check();
  REQUIRE(bad.has_value());
  CHECK(bad->key == "drivetrain.meshes[1].stiffness.table_file");
}

TEST_CASE("problem: a value out of its key's range is the config's check, not the problem's", "[problem]") {
  Config c = testing::Nominal();
  c.compare.accel_bound_rad_per_s2 = -1.0;  // an option of an experiment: not in the problem
  CHECK_FALSE(static_cast<const LearningProblem&>(c).Check().has_value());
  REQUIRE(c.Check().has_value());
  CHECK(c.Check()->key == "compare.accel_bound_rad_per_s2");
}

TEST_CASE("problem: WithProblem keeps the document and replaces the problem", "[problem]") {
  Config c = testing::Nominal();
  c.overrides = {"contact.half_backlash_um=120"};
  LearningProblem p = c;
  p.gear.half_backlash_m *= 2.0;
  const Config w = WithProblem(c, p);
  CHECK(w.gear.half_backlash_m == 2.0 * c.gear.half_backlash_m);
  CHECK(w.overrides == c.overrides);
  CHECK(w.compare.accel_bound_rad_per_s2 == c.compare.accel_bound_rad_per_s2);
  CHECK(ConfigHash(w) != ConfigHash(c));
}
