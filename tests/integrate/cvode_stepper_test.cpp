// The CVODE stepper alone, on y'' = -w^2 y: accuracy at the tolerance, a located root at
// the closed-form time, dense output, and a restart that keeps counting.

#include <catch2/catch.hpp>

#include <cmath>

#include "oscillator.hpp"
#include "gearilc/integrate/cvode_stepper.hpp"

using namespace gearilc;
using gearilc::testing::Oscillator;

namespace {
Numerics Tight() {
  Numerics n;
  n.rtol = 1e-10;
  n.atol_x_m = n.atol_v_m_per_s = 1e-12;
  n.max_step_s = 1e-3;
  return n;
}
}  // namespace

TEST_CASE("CVODE locates y = 0 falling at t = pi / (2 w)", "[cvode_stepper]") {
  const Numerics n = Tight();
  auto st = MakeCvodeStepper(n);
  Oscillator o;
  std::vector<Direction> dir = testing::kNoDirections;
  dir[0] = Direction::kFalling;
  st->Restart(&o, 0.0, testing::kOscStart, dir);
  st->SetStopTime(0.1);
  StepResult r;
  int steps = 0;
  do {
    r = st->Step(0.1);
    ++steps;
  } while (!r.root && !r.at_stop && steps < 100000);
  REQUIRE(r.root);
  CHECK(r.roots[0]);
  CHECK(r.t == Approx(3.141592653589793 / (2 * o.w)).epsilon(1e-8));
  // dense output inside the step
  const double tm = r.t - 1e-6;
  CHECK(st->StateAt(tm)[0] == Approx(std::cos(o.w * tm)).margin(1e-7));
  // a restart from the root: the next root is the rising crossing, half a period later
  dir[0] = Direction::kRising;
  st->Restart(&o, r.t, r.y, dir);
  const double t1 = r.t;
  do {
    r = st->Step(0.1);
  } while (!r.root && !r.at_stop);
  CHECK(r.t - t1 == Approx(3.141592653589793 / o.w).epsilon(1e-7));
  SolverStats s;
  st->AddStats(&s);
  CHECK(s.steps > 10);
  CHECK(s.rhs_evals > s.steps);
  CHECK(s.witness_evals > 0);
}

TEST_CASE("CVODE stops exactly at the stop time", "[cvode_stepper]") {
  auto st = MakeCvodeStepper(Tight());
  Oscillator o;
  st->Restart(&o, 0.0, testing::kOscStart, testing::kNoDirections);
  st->SetStopTime(0.0123);
  StepResult r;
  do {
    r = st->Step(0.0123);
  } while (!r.at_stop);
  CHECK(r.t == 0.0123);
  CHECK(r.y[0] == Approx(std::cos(o.w * 0.0123)).margin(1e-7));
}
