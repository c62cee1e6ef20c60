// The hybrid-system interface's own pieces: witness names and indices, and the event kinds
// of a mesh's mode changes.

#include <catch2/catch.hpp>

#include "gearilc/experiments/trial.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("a model's witnesses: four a mesh, indexed 4 mesh + surface, named by surface", "[hybrid_system]") {
  const auto sys = MakeSystem(testing::Nominal());
  const auto w = sys->Witnesses();
  REQUIRE(w.size() == 4);
  REQUIRE(sys->witness_count() == 4);
  for (std::size_t i = 0; i < w.size(); ++i) CHECK(WitnessIndex(w[i].mesh, w[i].surface) == i);
  CHECK(w[0].name == "upper_gap");
  CHECK(w[3].name == "stiffness_floor");
  CHECK(WitnessIndex(2, Surface::kTrialForce) == 10);
}

TEST_CASE("event kinds of a mesh's mode changes", "[hybrid_system]") {
  const Mode free{}, pos{Flank::kPositive, false, false}, neg{Flank::kNegative, false, false};
  CHECK(KindOf(pos, free, Flank::kPositive, Surface::kUpperGap) == EventKind::kContactLoss);
  CHECK(KindOf(free, pos, Flank::kPositive, Surface::kUpperGap) == EventKind::kReengagement);
  CHECK(KindOf(free, neg, Flank::kPositive, Surface::kLowerGap) == EventKind::kFlankSwitch);
  CHECK(KindOf(free, neg, Flank::kNone, Surface::kLowerGap) == EventKind::kReengagement);
  CHECK(KindOf(pos, Mode{Flank::kPositive, true, false}, Flank::kPositive, Surface::kTrialForce) ==
        EventKind::kTensileRelease);
  CHECK(KindOf(pos, Mode{Flank::kPositive, false, true}, Flank::kPositive, Surface::kFloor) == EventKind::kFloorEnter);
}
