// The split coordinates: x_c is the exact ZOH response of the reference oscillator, and a
// controlled trial integrated in split coordinates agrees with the direct path (stop and
// ReInit at every input change) and with RK4 stepping on the sample grid.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/pid.hpp"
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

TEST_CASE("theta_c and omega_c integrate the held acceleration, appended sample by sample", "[input_response]") {
  const double m = 11.3, k = 2.5e8, c = 4783.0, fs = 1e4;
  std::vector<double> F(300), a(300);
  for (std::size_t i = 0; i < F.size(); ++i) {
    F[i] = 300.0 * std::sin(0.07 * i);
    a[i] = 40.0 * std::cos(0.11 * i) + (i > 150 ? -25.0 : 0.0);
  }
  const InputResponse whole(F, fs, m, k, c);
  InputResponse online(fs, m, k, c);
  for (std::size_t i = 0; i < F.size(); ++i) online.Append(F[i], a[i]);
  CHECK(online.has_speed());
  CHECK_FALSE(whole.has_speed());
  // the force part does not depend on how the sequence arrived
  for (double t : {0.0, 0.0012345, 0.01, 0.0299}) {
    double x1, v1, x2, v2;
    whole.At(t, &x1, &v1);
    online.At(t, &x2, &v2);
    CHECK(x1 == x2);
    CHECK(v1 == v2);
  }
  // omega_c' = a and theta_c' = omega_c inside samples; the closed form against a sum
  double w_sum = 0.0, th_sum = 0.0;
  const double ts = 1.0 / fs;
  for (std::size_t i = 0; i < 200; ++i) {
    th_sum += w_sum * ts + 0.5 * a[i] * ts * ts;
    w_sum += a[i] * ts;
  }
  double th, w;
  online.SpeedAt(200.0 / fs, &th, &w);
  CHECK(w == Approx(w_sum).epsilon(1e-12));
  CHECK(th == Approx(th_sum).epsilon(1e-12));
  for (double t : {0.001234, 0.010123, 0.019876, 0.02655}) {
    const double h = 1e-9;
    double thp, wp, thm, wm;
    online.SpeedAt(t, &th, &w);
    online.SpeedAt(t + h, &thp, &wp);
    online.SpeedAt(t - h, &thm, &wm);
    CHECK((thp - thm) / (2 * h) == Approx(w).epsilon(1e-6));
    CHECK((wp - wm) / (2 * h) == Approx(online.AccelAt(t)).epsilon(1e-5));
  }
  // continuous where the acceleration jumps; past the last sample, its end
  double th1, w1, th2, w2;
  online.SpeedAt(151.0 / fs - 1e-13, &th1, &w1);
  online.SpeedAt(151.0 / fs, &th2, &w2);
  CHECK(th1 == Approx(th2).margin(1e-15));
  CHECK(w1 == Approx(w2).margin(1e-12));
  InputResponse partial(fs, m, k, c);
  for (std::size_t i = 0; i < 10; ++i) partial.Append(0.0, a[i]);
  partial.SpeedAt(10.0 / fs, &th1, &w1);
  online.SpeedAt(10.0 / fs, &th2, &w2);
  CHECK(th1 == Approx(th2).epsilon(1e-12));
  CHECK(w1 == Approx(w2).epsilon(1e-12));
}

TEST_CASE("a speed-PID trial: split coordinates, direct ReInit and RK4 agree", "[input_response][crosscheck]") {
  // the online controller's acceleration is held in omega_c; the direct path restarts CVODE
  // at every sample, RK4 steps on the grid: three ways to the same trial
  Config c = testing::Nominal();
  const Plant plant = MakePlant(c);
  const auto& o = c.compare;
  Numerics split = c.numerics, direct = c.numerics, rk = c.numerics;
  split.zoh_split = true;
  direct.zoh_split = false;
  rk.integrator = IntegratorKind::kRk4;
  for (auto form : {SpeedPid::Form::kPositional, SpeedPid::Form::kIncremental}) {
    const PidGains gains = form == SpeedPid::Form::kPositional ? PidGains{o.pid_kp, o.pid_ki, o.pid_kd}
                                                               : PidGains{o.ipid_kp, o.ipid_ki, o.ipid_kd};
    std::vector<std::vector<std::pair<const char*, double>>> values;
    std::vector<long> reinits;
    for (const Numerics* n : {&split, &direct, &rk}) {
      SpeedPid pid(form, gains, o.accel_bound_rad_per_s2, plant.derived().x_bias_m, c.sampling.rate_Hz);
      TrialInput in;
      in.controller = &pid;
      const TrialResult r = SimulateTrial(plant, c.sampling, *n, in);
      values.push_back(MetricValues(ComputeMetrics(r, c.windows, c.sampling)));
      reinits.push_back(r.stats.reinits);
      CHECK(pid.peak_accel() > 0.1 * pid.bound());  // the controller acted
    }
    CHECK(reinits[0] < 500);     // the split path restarts at events and stages only
    CHECK(reinits[1] > 19000);   // the direct one at every sample too
    for (std::size_t i = 0; i < values[0].size(); ++i) {
      INFO(values[0][i].first << ": split " << values[0][i].second << ", direct " << values[1][i].second
                              << ", rk4 " << values[2][i].second);
      CHECK(RelativeChange(values[0][i].second, values[1][i].second) < 1e-4);
      CHECK(RelativeChange(values[0][i].second, values[2][i].second) < 2e-3);
    }
  }
}

TEST_CASE("a decayed reference rests at zero, never in subnormal doubles", "[input_response]") {
  // a force pulse, then 3 s of free decay (sigma = c / 2m = 212 /s: e^-636 is far below the
  // smallest normal double): the state reaches exact zero instead of crawling through the
  // subnormals, where arithmetic is ~100x slower
  const double m = 11.3, k = 2.5e8, c = 4783.0, fs = 1e4;
  std::vector<double> F(30000, 0.0);
  for (std::size_t i = 0; i < 50; ++i) F[i] = 500.0;
  const InputResponse r(F, fs, m, k, c);
  for (std::size_t i = 0; i < F.size(); i += 7) {
    double x, v;
    r.At(i / fs + 0.3 / fs, &x, &v);
    INFO("t = " << i / fs << " s: x_c = " << x << ", v_c = " << v);
    REQUIRE((x == 0.0 || std::fabs(x) >= 1e-300));
    REQUIRE((v == 0.0 || std::fabs(v) >= 1e-300));
  }
  double x, v;
  r.At(2.9, &x, &v);
  CHECK(x == 0.0);
  CHECK(v == 0.0);
  r.At(0.003, &x, &v);  // early on, the response is the closed form's
  CHECK(std::fabs(x) > 1e-7);
}
