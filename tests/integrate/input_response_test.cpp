// The split coordinates: x_c is the exact ZOH response of the reference oscillator, and a
// controlled trial integrated in split coordinates agrees with the direct path (stop and
// ReInit at every input change) and with RK4 stepping on the sample grid.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/trial.hpp"
#include "gearilc/integrate/input_response.hpp"
#include "gearilc/learner/projection.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("x_c satisfies the reference oscillator under the held force", "[input_response]") {
  const double m = 11.3, k = 2.5e8, c = 4783.0, fs = 1e4;
  std::vector<double> F(200);
  for (std::size_t i = 0; i < F.size(); ++i) F[i] = 300.0 * std::sin(0.07 * i) + (i > 100 ? 150.0 : 0.0);
  const InputResponse r(F, fs, m, k, c);
  // residual of m x'' + c x' + k x - F inside samples, x'' by central differences of v
  for (double t : {0.001234, 0.004567, 0.010123, 0.015567, 0.019876}) {  // inside samples
    const double h = 1e-9;
    double x, v, xp, vp, xm, vm;
    r.At(t, &x, &v);
    r.At(t + h, &xp, &vp);
    r.At(t - h, &xm, &vm);
    CHECK((xp - xm) / (2 * h) == Approx(v).epsilon(1e-5));
    const double a = (vp - vm) / (2 * h);
    CHECK(m * a + c * v + k * x == Approx(r.ForceAt(t)).margin(1e-3 * 300.0));
  }
  // continuous across a sample boundary where the force jumps
  double x1, v1, x2, v2;
  r.At(101.0 / fs - 1e-13, &x1, &v1);
  r.At(101.0 / fs, &x2, &v2);
  CHECK(x1 == Approx(x2).margin(1e-15));
  CHECK(v1 == Approx(v2).margin(1e-10));
}

TEST_CASE("a controlled trial: split coordinates, direct ReInit and RK4 agree", "[input_response][crosscheck]") {
  Config c = testing::Nominal();
  // a bounded input with a mesh-band component, shaped like a learned one
  TrialInput in;
  in.u_kN.assign(20001, 0.0);
  for (std::size_t k = 3000; k < 19500; ++k) {
    const double t = k / 1e4;
    in.u_kN[k] = 0.5 * std::sin(2 * M_PI * 25.0 * 10.0 * t * t) * std::sin(M_PI * (t - 0.3) / 1.65);
  }
  in.u_kN = learner::ProjectIncrement(learner::ProjectAmplitude(in.u_kN, -0.7, 0.7), 0.2);
  const Plant plant = MakePlant(c);
  Numerics split = c.numerics, direct = c.numerics, rk = c.numerics;
  split.zoh_split = true;
  direct.zoh_split = false;
  rk.integrator = IntegratorKind::kRk4;
  const auto a = ComputeMetrics(SimulateTrial(plant, c.sampling, split, in), c.windows, c.sampling);
  const auto b = ComputeMetrics(SimulateTrial(plant, c.sampling, direct, in), c.windows, c.sampling);
  const auto r = ComputeMetrics(SimulateTrial(plant, c.sampling, rk, in), c.windows, c.sampling);
  const auto va = MetricValues(a), vb = MetricValues(b), vr = MetricValues(r);
  for (std::size_t i = 0; i < va.size(); ++i) {
    INFO(va[i].first << ": split " << va[i].second << ", direct " << vb[i].second << ", rk4 " << vr[i].second);
    CHECK(RelativeChange(va[i].second, vb[i].second) < 1e-4);
    CHECK(RelativeChange(va[i].second, vr[i].second) < 2e-3);
  }
}
