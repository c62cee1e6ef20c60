// Window indexing and the metric definitions of docs/model.md.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/integrate/integrator.hpp"
#include "gearilc/metrics/metrics.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("the mid window holds 2001 samples, k = 4000 .. 6000", "[metrics]") {
  const Config c = testing::Nominal();
  const auto w = SamplesBetween(0.40, 0.60, c.sampling, 20001);
  CHECK(w.begin == 4000);
  CHECK(w.end == 6000);
  CHECK(w.count() == 2001);
  const auto s = SamplesBetween(1.0, 2.0, c.sampling, 20001);
  CHECK(s.begin == 10000);
  CHECK(s.end == 20000);
}

TEST_CASE("AC RMS is the population standard deviation; p2p is max - min", "[metrics]") {
  std::vector<double> v(10000);
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = 7.0 + 3.0 * std::sin(2 * M_PI * k / 100.0);
  CHECK(AcRms(v) == Approx(3.0 / std::sqrt(2.0)).epsilon(1e-12));
  CHECK(PeakToPeak(v) == Approx(6.0).epsilon(1e-9));
  CHECK(Mean(v) == Approx(7.0).epsilon(1e-12));
  std::vector<double> two{1.0, 3.0};
  CHECK(AcRms(two) == Approx(1.0));  // population, not sample, deviation
}

TEST_CASE("contact loss and re-engagements on the grid", "[metrics]") {
  const Config c = testing::Nominal();
  TrialResult r;
  for (long k = 0; k <= 20000; ++k) {
    Observation o{};
    // dead zone on k = 3999 (just before the window), 4100..4109 and 5000
    o.I_c = (k == 3999 || (k >= 4100 && k < 4110) || k == 5000) ? 0 : 1;
    r.trace.Append(k / 1e4, 160e-6, 0, 0, 0, o);
  }
  const auto m = ComputeMetrics(r, c.windows, c.sampling);
  CHECK(m.contact_loss_pct == Approx(100.0 * 11 / 2001));
  CHECK(m.reengagements == 3);  // k = 4000 counts: its predecessor lies before the window
}

TEST_CASE("impact severity over the mid window: max, mean and energy of the located impacts", "[metrics]") {
  Config c = testing::Nominal();
  TrialResult r;
  Observation o{};
  o.I_c = 1;
  for (int k = 0; k <= 20000; ++k) r.trace.Append(k * 1e-4, 160e-6, 0.0, 0.0, 0.0, o);
  auto impact = [](double t, EventKind kind, double v) {
    Event e{t, kind, 1};
    e.approach_velocity_m_per_s = v;
    e.impact_energy_J = 0.5 * 11.3 * v * v;
    return e;
  };
  r.events = {impact(0.30, EventKind::kReengagement, 0.9),   // before the window: not counted
              impact(0.45, EventKind::kReengagement, 0.2),
              {0.47, EventKind::kContactLoss, 0},            // no impact
              impact(0.50, EventKind::kFlankSwitch, 0.4),
              impact(0.55, EventKind::kReengagement, 0.3)};
  const TrialMetrics m = ComputeMetrics(r, c.windows, c.sampling);
  CHECK(m.impacts_in_window == 3);
  CHECK(m.impact_velocity_max_m_per_s == Approx(0.4));
  CHECK(m.impact_velocity_mean_m_per_s == Approx(0.3));
  CHECK(m.impact_energy_max_J == Approx(0.5 * 11.3 * 0.16));
  // no impacts: zeros, with the count saying so
  r.events.clear();
  const TrialMetrics none = ComputeMetrics(r, c.windows, c.sampling);
  CHECK(none.impacts_in_window == 0);
  CHECK(none.impact_velocity_max_m_per_s == 0.0);
  CHECK(none.impact_velocity_mean_m_per_s == 0.0);
}

TEST_CASE("a metric that is not finite is a solver failure naming it, never a result", "[metrics]") {
  const Config c = testing::Nominal();
  for (const double bad : {std::nan(""), HUGE_VAL}) {
    TrialResult r;
    for (long k = 0; k <= 20000; ++k) {
      Observation o{};
      o.I_c = 1;
      // the state runs away from sample 4500 on (inside the mid window)
      const double x = k < 4500 ? 160e-6 : bad;
      r.trace.Append(k / 1e4, x, 0, 0, 0, o);
    }
    try {
      (void)ComputeMetrics(r, c.windows.Effective(c.task), c.sampling, c.gear.teeth_pinion);
      FAIL("no SolverFailure for a non-finite trace");
    } catch (const SolverFailure& e) {
      CHECK_THAT(e.what(), Catch::Contains("the metric dte_ac_rms_um is"));
      CHECK(e.t_s() == Approx(0.45));  // the first sample whose state is not finite
    }
  }
}

TEST_CASE("the mesh-order amplitudes are fitted with every excited order, so a runout does not leak", "[metrics]") {
  // a DTE of known lines on a run-up's phase over the mid window (0.4-0.6 s): mesh orders
  // 12 / 4 / 1.5 um, a gear runout (order 0.5) of 15 um, a pinion eccentricity of 5 um
  const Config c = testing::Nominal();
  TrialResult r;
  for (long k = 0; k <= 20000; ++k) {
    const double t = k / 1e4, th = 80.0 * t + 60.0 * t * t;
    const double x = 1e-6 * (12.0 * std::sin(25 * th) + 4.0 * std::sin(50 * th + 0.6) + 1.5 * std::sin(75 * th - 1.1) +
                             15.0 * std::sin(0.5 * th) + 5.0 * std::sin(th + 1.0));
    r.trace.Append(t, 160e-6 + x, 0, th, 80.0 + 120.0 * t, Observation{});
  }
  ExcitedOrders orders;
  orders.mesh = {25, 50, 75};
  orders.others = {0.5, 1.0};
  const TrialMetrics m = ComputeMetrics(r, c.windows, c.sampling, orders);
  CHECK(m.dte_order_um[0] == Approx(12.0).epsilon(1e-3));
  CHECK(m.dte_order_um[1] == Approx(4.0).epsilon(1e-3));
  CHECK(m.dte_order_um[2] == Approx(1.5).epsilon(1e-3));
  // the mesh orders alone read the runout's leakage into order 3
  const TrialMetrics mesh_only = ComputeMetrics(r, c.windows, c.sampling, c.gear.teeth_pinion);
  CHECK(std::fabs(mesh_only.dte_order_um[2] / 1.5 - 1.0) > 1e-3);
}
