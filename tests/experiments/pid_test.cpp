// Speed-channel PIDs: the two forms, the bound, and a controlled trial through both
// integrators; the comparison shows the channel-objective point.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/trial.hpp"
#include "gearilc/experiments/pid.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("unsaturated, the incremental PID is the positional PID differenced", "[pid]") {
  const PidGains g{0.2, 2.0, 1e-4};
  SpeedPid a(SpeedPid::Form::kPositional, g, 1e9, 160e-6, 1e4), b(SpeedPid::Form::kIncremental, g, 1e9, 160e-6, 1e4);
  a.Reset();
  b.Reset();
  for (long k = 0; k < 5000; ++k) {
    const MeshState x{160e-6 + 20e-6 * std::sin(0.3 * k) + 1e-6 * std::cos(0.01 * k), 0, 0, 0};
    HeldInput ha, hb;
    a.Act(k, k / 1e4, x, &ha);
    b.Act(k, k / 1e4, x, &hb);
    REQUIRE(ha.a_extra_rad_per_s2 == Approx(hb.a_extra_rad_per_s2).margin(1e-9));
    REQUIRE(ha.F_c_N == 0.0);
  }
}

TEST_CASE("both PIDs respect the acceleration bound and push against the DTE", "[pid]") {
  for (auto form : {SpeedPid::Form::kPositional, SpeedPid::Form::kIncremental}) {
    SpeedPid p(form, {5.0, 100.0, 1e-3}, 20.0, 160e-6, 1e4);
    p.Reset();
    HeldInput h;
    p.Act(0, 0, MeshState{170e-6, 0, 0, 0}, &h);  // DTE 10 um above the bias: slow down
    CHECK(h.a_extra_rad_per_s2 < 0.0);
    for (long k = 1; k < 2000; ++k) {
      p.Act(k, k / 1e4, MeshState{160e-6 + 50e-6 * std::sin(0.5 * k), 0, 0, 0}, &h);
      REQUIRE(std::fabs(h.a_extra_rad_per_s2) <= 20.0);
    }
    CHECK(p.peak_accel() == Approx(20.0));  // these gains do saturate
  }
}

TEST_CASE("a PID trial: CVODE and RK4 agree, the bound holds on the trace", "[pid][crosscheck]") {
  Config c = testing::Nominal();
  const Plant plant = MakePlant(c);
  SpeedPid pid(SpeedPid::Form::kPositional, {0.2, 2.0, 1e-4}, 20.0, plant.derived().x_bias_m, 1e4);
  TrialInput in;
  in.controller = &pid;
  const auto cv = RunTrial(c, "pid", false, in);
  c.numerics.integrator = IntegratorKind::kRk4;
  const auto rk = RunTrial(c, "pid", false, in);
  const auto a = MetricValues(cv.metrics), b = MetricValues(rk.metrics);
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO(a[i].first << ": cvode " << a[i].second << ", rk4 " << b[i].second);
    CHECK(RelativeChange(a[i].second, b[i].second) < 2e-3);
  }
  double peak = 0, dev = 0;
  const auto& tr = cv.result.trace;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    peak = std::max(peak, std::fabs(tr.a_ctrl_rad_per_s2[k]));
    dev = std::max(dev, std::fabs(tr.omega_avg_rad_per_s[k] - c.task.SpeedAt(tr.t_s[k])));
  }
  CHECK(peak <= 20.0);
  CHECK(peak > 1.0);  // the controller did act
  CHECK(dev > 0.1);   // and the mean speed is an integrated state that it moved
}


TEST_CASE("the positional PID does not integrate while saturated", "[pid]") {
  const double x_bias = 160e-6;
  SpeedPid p(SpeedPid::Form::kPositional, {1.0, 100.0, 0.0}, 20.0, x_bias, 1e4);
  p.Reset();
  HeldInput h;
  long k = 0;
  for (; k < 1000; ++k) p.Act(k, k / 1e4, MeshState{x_bias - 10e-6, 0, 0, 0}, &h);  // e = +10 um: saturated
  CHECK(h.a_extra_rad_per_s2 == 20.0);
  p.Act(k, k / 1e4, MeshState{x_bias, 0, 0, 0}, &h);  // e = 0: the integral alone, held where the bound began
  CHECK(h.a_extra_rad_per_s2 == Approx(10.0).epsilon(0.02));
}
