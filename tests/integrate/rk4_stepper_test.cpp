// The RK4 stepper alone, on y'' = -w^2 y: fourth-order convergence and exact sample times.

#include <catch2/catch.hpp>

#include <cmath>

#include "oscillator.hpp"
#include "gearilc/integrate/rk4_stepper.hpp"

using namespace gearilc;
using gearilc::testing::Oscillator;

namespace {

double ErrorAt(double step_s, double t_end) {
  Sampling s;
  s.rate_Hz = 1000.0;
  Numerics n;
  n.rk4_step_s = step_s;
  auto st = MakeRk4Stepper(s, n);
  Oscillator o;
  st->Restart(&o, 0.0, testing::kOscStart, testing::kNoDirections);
  st->SetStopTime(t_end);
  StepResult r;
  do {
    r = st->Step(t_end);
  } while (!r.at_stop);
  CHECK(r.t == t_end);
  return std::fabs(r.y[0] - std::cos(o.w * t_end));
}
}  // namespace

TEST_CASE("RK4 converges at fourth order", "[rk4_stepper]") {
  // at w t = 7 pi / 4, where the phase error shows (at a peak only the amplitude error would)
  const double e1 = ErrorAt(1e-4, 0.0175), e2 = ErrorAt(5e-5, 0.0175);
  CHECK(e1 / e2 == Approx(16.0).epsilon(0.05));
}

TEST_CASE("RK4 step ends land on the sample grid exactly, dense output between", "[rk4_stepper]") {
  Sampling s;
  s.rate_Hz = 1000.0;
  Numerics n;
  n.rk4_step_s = 2.5e-4;
  auto st = MakeRk4Stepper(s, n);
  Oscillator o;
  st->Restart(&o, 0.0, testing::kOscStart, testing::kNoDirections);
  st->SetStopTime(0.003);
  std::vector<double> ends;
  for (int i = 0; i < 12; ++i) ends.push_back(st->Step(0.003).t);
  CHECK(ends[3] == 1.0 / 1000.0);
  CHECK(ends[7] == 2.0 / 1000.0);
  CHECK(ends[11] == 0.003);
  const StateVector mid = st->StateAt(0.003 - 1e-4);
  CHECK(mid[0] == Approx(std::cos(o.w * (0.003 - 1e-4))).margin(1e-6));
}
