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

namespace {
// the nominal pair's stiffness along a three-stage task (1000 rpm at 0.5 s, 200 rpm at 0.8 s)
ReferenceStiffness Along() {
  ReferenceStiffness a;
  a.teeth = 25;
  a.angle_offset_rad = 160e-6 / 0.10572;
  a.terms = {{1, 0.0584 * 2.5e8, 0.2833}, {2, 0.0599 * 2.5e8, -0.025}};
  const double w = 1000.0 * M_PI / 30.0, a0 = w / 0.5, a1 = (200.0 * M_PI / 30.0 - w) / 0.3;
  a.task = {{0.0, 0.0, 0.0, a0}, {0.5, 0.5 * a0 * 0.25, w, a1}, {0.8, 0.5 * a0 * 0.25 + w * 0.3 + 0.5 * a1 * 0.09, 200.0 * M_PI / 30.0, 0.0}};
  a.omega_max_rad_per_s = w;
  return a;
}
// its stiffness at t written out (not from the series)
double KAlong(const ReferenceStiffness& a, double t) {
  std::size_t p = 0;
  while (p + 1 < a.task.size() && a.task[p + 1].t_begin_s <= t) ++p;
  const auto& q = a.task[p];
  const double d = t - q.t_begin_s;
  const double phi = a.teeth * (q.theta_rad + q.omega_rad_per_s * d + 0.5 * q.accel_rad_per_s2 * d * d + a.angle_offset_rad);
  double k = 2.5e8;
  for (const auto& term : a.terms) k += term.amplitude_N_per_m * std::cos(term.order * phi + term.phase_rad);
  return k;
}
}  // namespace

TEST_CASE("x_c with the stiffness along the task: its oscillator, by an independent integration",
          "[input_response]") {
  const double m = 11.3, k = 2.5e8, c = 4783.0, fs = 1e4;
  const ReferenceStiffness along = Along();
  // 0.3 kN at 300 Hz held, from 0.45 s to 0.55 s (across the first stage switch)
  const std::size_t i0 = 4500, n = 1000;
  std::vector<double> F(i0 + n, 0.0);
  for (std::size_t i = i0; i < F.size(); ++i) F[i] = 300.0 * std::sin(2 * M_PI * 300.0 * i / fs) + 120.0;
  const InputResponse r(fs, m, k, c, along);
  REQUIRE(r.varying());
  InputResponse whole = r;
  for (double f : F) whole.Append(f, 0.0);
  // classical RK4 at 1/200 of a sample on m x'' + c x' + k(t) x = F, k(t) written out
  double x = 0.0, v = 0.0, max_dx = 0.0, max_x = 0.0, max_dv = 0.0, max_v = 0.0;
  const int sub = 200;
  const double h = 1.0 / fs / sub;
  for (std::size_t i = i0; i < F.size(); ++i) {
    const double t0 = static_cast<double>(i) / fs;
    auto acc = [&](double t, double xx, double vv) { return (F[i] - c * vv - KAlong(along, t) * xx) / m; };
    for (int j = 0; j < sub; ++j) {
      const double t = t0 + j * h;
      const double k1x = v, k1v = acc(t, x, v);
      const double k2x = v + 0.5 * h * k1v, k2v = acc(t + 0.5 * h, x + 0.5 * h * k1x, v + 0.5 * h * k1v);
      const double k3x = v + 0.5 * h * k2v, k3v = acc(t + 0.5 * h, x + 0.5 * h * k2x, v + 0.5 * h * k2v);
      const double k4x = v + h * k3v, k4v = acc(t + h, x + h * k3x, v + h * k3v);
      x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
    double xs, vs, ks;
    whole.At(static_cast<double>(i + 1) / fs - 1e-15, &xs, &vs, &ks);
    max_dx = std::max(max_dx, std::fabs(xs - x)), max_x = std::max(max_x, std::fabs(x));
    max_dv = std::max(max_dv, std::fabs(vs - v)), max_v = std::max(max_v, std::fabs(v));
  }
  // RK4's own error at this step is ~1e-13 of the motion; a reference at the mean stiffness
  // is 5 % away, one a sample late 30 %
  CHECK(max_dx < 1e-10 * max_x);
  CHECK(max_dv < 1e-10 * max_v);
  CHECK(max_x > 1e-7);
  // the stiffness it reports is the stiffness along the task, inside samples and at a switch
  for (double t : {0.4512345, 0.4999999, 0.5, 0.5000001, 0.53217}) {
    double xs, vs, ks;
    whole.At(t, &xs, &vs, &ks);
    CHECK(ks == Approx(KAlong(along, t)).epsilon(1e-13));
  }
  // continuous across a sample boundary where the force jumps
  double x1, v1, k1, x2, v2, k2;
  whole.At(4701.0 / fs - 1e-13, &x1, &v1, &k1);
  whole.At(4701.0 / fs, &x2, &v2, &k2);
  CHECK(x1 == Approx(x2).margin(1e-15));
  CHECK(v1 == Approx(v2).margin(1e-10));
  // before the input starts it is at rest
  double x0, v0, k0;
  whole.At(0.3, &x0, &v0, &k0);
  CHECK(x0 == 0.0);
  CHECK(v0 == 0.0);
}

TEST_CASE("x_c with the stiffness along the task: the closed form without harmonics, the mean where its series "
          "would not converge", "[input_response]") {
  const double m = 11.3, k = 2.5e8, c = 4783.0;
  std::vector<double> F(400);
  for (std::size_t i = 0; i < F.size(); ++i) F[i] = 300.0 * std::sin(0.07 * i) + (i > 100 ? 150.0 : 0.0);
  // harmonics of zero amplitude: the series is the closed form's oscillator
  ReferenceStiffness flat = Along();
  for (auto& t : flat.terms) t.amplitude_N_per_m = 0.0;
  InputResponse series(1e4, m, k, c, flat);
  REQUIRE(series.varying());
  for (double f : F) series.Append(f, 0.0);
  const InputResponse closed(F, 1e4, m, k, c);
  for (double t : {0.001234, 0.0101, 0.02, 0.0351, 0.03999}) {
    double xa, va, xb, vb;
    series.At(t, &xa, &va);
    closed.At(t, &xb, &vb);
    CHECK(xa == Approx(xb).epsilon(1e-12).margin(1e-20));
    CHECK(va == Approx(vb).epsilon(1e-12).margin(1e-16));
  }
  // at 1 kHz sampling w h = 4.7 and Z w h = 2.6: the mean, in closed form
  const InputResponse coarse(1e3, m, k, c, Along());
  CHECK_FALSE(coarse.varying());
}

TEST_CASE("x_c along the task past the last sample: its force held on, given up when another comes",
          "[input_response]") {
  // what a step that runs ahead of an online input reads: the last force held sample by
  // sample, bit for bit what appending it again gives; a different force appended then
  // replaces those samples (and the time last asked for is asked again)
  const double m = 11.3, k = 2.5e8, c = 4783.0, fs = 1e4;
  std::vector<double> F(5100);
  for (std::size_t i = 0; i < F.size(); ++i) F[i] = 300.0 * std::sin(0.07 * i) + 50.0;
  auto make = [&](std::size_t n) {
    InputResponse r(fs, m, k, c, Along());
    for (std::size_t i = 0; i < n; ++i) r.Append(F[i], 0.0);
    return r;
  };
  InputResponse online = make(5000);
  const double t = (5000 + 2.5) / fs;  // two samples and a half past the last one
  double x, v, kk;
  online.At(t, &x, &v, &kk);
  InputResponse held = make(5000);
  for (int j = 0; j < 3; ++j) held.Append(F[4999], 0.0);
  double xh, vh, kh;
  held.At(t, &xh, &vh, &kh);
  CHECK(x == xh);
  CHECK(v == vh);
  CHECK(kk == kh);
  // another force on sample 5000: the held-on samples go
  online.Append(F[5000], 0.0);
  online.At(t, &x, &v, &kk);
  const InputResponse fresh = make(5001);
  double xf, vf, kf;
  fresh.At(t, &xf, &vf, &kf);
  CHECK(x == xf);
  CHECK(v == vf);
  CHECK(std::fabs(x - xh) > 1e-12 * std::fabs(xh));  // and they did differ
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
