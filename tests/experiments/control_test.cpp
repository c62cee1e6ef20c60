// The force channel: the actuator's delay, lag and rate limit against their definitions, and
// the feedback term u_fb against the static closed forms of the linear mesh oscillator.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/control.hpp"
#include "gearilc/experiments/learning.hpp"
#include "gearilc/experiments/trial.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("the actuator: a pure delay, the exact held first-order lag, a rate limit", "[control]") {
  const double fs = 10000.0;
  ActuatorOptions d;
  d.delay_samples = 7;
  Actuator delay(d, fs);
  for (int k = 0; k < 20; ++k) CHECK(delay.Step(k == 3 ? 5.0 : 0.0) == (k == 10 ? 5.0 : 0.0));
  // the lag's step response at the samples is the continuous one, 1 - exp(-2 pi f t)
  ActuatorOptions l;
  l.bandwidth_Hz = 500.0;
  Actuator lag(l, fs);
  for (int k = 0; k < 50; ++k)
    CHECK(lag.Step(1.0) == Approx(1.0 - std::exp(-2.0 * M_PI * 500.0 * (k + 1) / fs)).epsilon(1e-12));
  // interval_mean: the force held over sample k is the mean of the continuous step response
  // over [kT, (k+1)T], 1 - exp(-a k T) (1 - exp(-a T)) / (a T), a = 2 pi f_b; checked against
  // the closed form and against a midpoint quadrature of 1 - exp(-a t) itself
  ActuatorOptions m = l;
  m.discretisation = LagDiscretisation::kIntervalMean;
  Actuator mean(m, fs);
  const double a_rad_per_s = 2.0 * M_PI * 500.0, T = 1.0 / fs;
  for (int k = 0; k < 50; ++k) {
    const double got = mean.Step(1.0);
    CHECK(got == Approx(1.0 - std::exp(-a_rad_per_s * k * T) * (1.0 - std::exp(-a_rad_per_s * T)) / (a_rad_per_s * T))
                     .epsilon(1e-12));
    double quad = 0.0;
    for (int i = 0; i < 1000; ++i) quad += 1.0 - std::exp(-a_rad_per_s * (k + (i + 0.5) / 1000.0) * T);
    CHECK(got == Approx(quad / 1000.0).epsilon(1e-7));  // the midpoint rule: ~1e-8
  }
  // and the lead it removes: a 417 Hz command through a 2 kHz lag, the end value leads the
  // continuous lag's interval means by 0.4-0.5 of a sample (0.10 rad at 10 kHz)
  ActuatorOptions fast;
  fast.bandwidth_Hz = 2000.0;
  ActuatorOptions fast_mean = fast;
  fast_mean.discretisation = LagDiscretisation::kIntervalMean;
  std::vector<double> u_sin;
  for (int k = 0; k < 20000; ++k) u_sin.push_back(std::sin(2.0 * M_PI * 417.0 * k / fs));
  auto phase = [&](const std::vector<double>& y) {  // of the 417 Hz component over the last second
    double c = 0.0, sn = 0.0;
    for (int k = 10000; k < 20000; ++k) {
      c += y[static_cast<std::size_t>(k)] * std::cos(2.0 * M_PI * 417.0 * k / fs);
      sn += y[static_cast<std::size_t>(k)] * std::sin(2.0 * M_PI * 417.0 * k / fs);
    }
    return std::atan2(c, sn);
  };
  const double lead = phase(Actuate(fast, fs, u_sin)) - phase(Actuate(fast_mean, fs, u_sin));
  const double sample_rad = 2.0 * M_PI * 417.0 / fs;
  CHECK(lead > 0.35 * sample_rad);  // 0.104 rad: 0.40 of a sample
  CHECK(lead < 0.5 * sample_rad);
  ActuatorOptions r;
  r.rate_limit_kN_per_s = 100.0;  // 10 N per sample
  Actuator rate(r, fs);
  for (int k = 0; k < 30; ++k) CHECK(rate.Step(200.0) == Approx(std::min(200.0, 10.0 * (k + 1))));
  // the sequence form agrees with the sample form, and the ideal actuator changes nothing
  const std::vector<double> u = {0.0, 0.1, 0.3, 0.3, -0.2, 0.0};
  CHECK(Actuate(ActuatorOptions{}, fs, u) == u);
  const auto a = Actuate(l, fs, u);
  Actuator again(l, fs);
  for (std::size_t k = 0; k < u.size(); ++k) CHECK(a[k] == Approx(again.Step(1000.0 * u[k]) / 1000.0));
}

namespace {
Config LinearWithStep(double step_N) {
  Config c = testing::LinearOscillator(30.0);
  DisturbanceTerm s;
  s.kind = DisturbanceKind::kStep;
  s.amplitude_N = step_N;
  s.time_s = 0.5;
  c.gear.disturbance = {s};
  return c;
}
}  // namespace

TEST_CASE("u_fb: P feedback stiffens the static deflection, PID removes it", "[control]") {
  const double dF = 600.0;
  Config c = LinearWithStep(dF);
  const double k = c.gear.mesh_stiffness_N_per_m;
  const Plant plant = MakePlant(c);
  const double x_bias = plant.derived().x_bias_m;
  // open loop: dF / k
  const auto open = RunTrial(c, "open", false).result;
  CHECK(open.trace.x_rel_m.back() - x_bias == Approx(dF / k).epsilon(1e-6));
  // P: kp kN/um is 1e9 kp N/m of extra stiffness, so dF / (k + 1e9 kp); gains well inside
  // what a loop sampled at 10 kHz tolerates (its half-sample delay costs about kp' / (2 fs)
  // of damping: 1000 N s/m here, against c_m = 4783 and kd's 2000)
  c.control.feedback.law = FeedbackLaw::kPd;
  c.control.feedback.kp_kN_per_um = 0.02;
  c.control.feedback.kd_kN_s_per_um = 2e-6;
  Validate(c);
  const auto pd = RunTrial(c, "pd", false).result;
  CHECK(pd.trace.x_rel_m.back() - x_bias == Approx(dF / (k + 2e7)).epsilon(1e-6));
  CHECK(pd.trace.F_cmd_N.back() == Approx(-2e7 * dF / (k + 2e7)).epsilon(1e-6));
  CHECK(pd.trace.F_c_N == pd.trace.F_cmd_N);  // an ideal actuator
  CHECK(pd.trace.T_pinion_N_m.back() == Approx(plant.derived().base_radius_pinion_m * pd.trace.F_c_N.back()));
  // PID: no static deflection left
  c.control.feedback.law = FeedbackLaw::kPid;
  c.control.feedback.ki_kN_per_um_s = 5.0;  // the slow pole at ki' / (k + kp') = 19 /s
  const auto pid = RunTrial(c, "pid", false).result;
  INFO("pid: x - x_bias " << pid.trace.x_rel_m.back() - x_bias << " m, F_cmd " << pid.trace.F_cmd_N.back());
  CHECK(std::fabs(pid.trace.x_rel_m.back() - x_bias) < 1e-3 * dF / k);
  CHECK(pid.trace.F_c_N.back() == Approx(-dF).epsilon(1e-3));
  // the bound holds and the integral does not wind up past it
  c.control.feedback.bound_kN = 0.2;
  const auto bounded = RunTrial(c, "bounded", false).result;
  double peak = 0.0;
  for (double F : bounded.trace.F_c_N) peak = std::max(peak, std::fabs(F));
  CHECK(peak <= 200.0 + 1e-9);
  CHECK(bounded.trace.x_rel_m.back() - x_bias == Approx((dF - 200.0) / k).epsilon(1e-4));
}

TEST_CASE("an actuator delay shifts the applied force; the learner still learns on what it commanded", "[control]") {
  Config c = testing::Nominal();
  c.learning.trials = 2;
  c.control.actuator.delay_samples = 10;
  const auto run = RunLearning(c, false);
  REQUIRE(run.results.size() == 3);
  const auto& tr = run.results[1].trace;
  const auto& u = run.u_exec_kN[1];
  for (std::size_t k = 0; k + 10 < u.size(); k += 97) {
    CHECK(tr.F_cmd_N[k] == Approx(1000.0 * u[k]).margin(1e-12));
    CHECK(tr.F_c_N[k + 10] == Approx(1000.0 * u[k]).margin(1e-12));
  }
}

TEST_CASE("u_fb's integral does not wind up while the feedback is saturated", "[control]") {
  Config c = testing::LinearOscillator(30.0);
  DisturbanceTerm on, off;
  on.kind = off.kind = DisturbanceKind::kStep;
  on.amplitude_N = 600.0;
  on.time_s = 0.3;
  off.amplitude_N = -600.0;
  off.time_s = 1.5;
  c.gear.disturbance = {on, off};
  c.control.feedback.law = FeedbackLaw::kPid;
  c.control.feedback.kp_kN_per_um = 0.02;
  c.control.feedback.kd_kN_s_per_um = 2e-6;
  c.control.feedback.ki_kN_per_um_s = 5.0;
  c.control.feedback.bound_kN = 0.2;
  Validate(c);
  const Plant plant = MakePlant(c);
  const auto r = RunTrial(c, "windup", false).result;
  const double x_bias = plant.derived().x_bias_m, k = c.gear.mesh_stiffness_N_per_m;
  INFO("end: x - x_bias " << r.trace.x_rel_m.back() - x_bias << " m, F_c " << r.trace.F_c_N.back() << " N");
  // the load is gone at 1.5 s: the integral, held at the bound while saturated, has decayed by 2 s
  CHECK(std::fabs(r.trace.x_rel_m.back() - x_bias) < 1e-3 * 600.0 / k);
  CHECK(std::fabs(r.trace.F_c_N.back()) < 1.0);
}
