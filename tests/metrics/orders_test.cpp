// Order amplitudes by projection on the rotation phase, against signals built from orders.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/io/config.hpp"
#include "gearilc/experiments/trial.hpp"
#include "gearilc/metrics/metrics.hpp"
#include "gearilc/metrics/orders.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("orders of a signal built from orders come back, at constant and varying speed", "[orders]") {
  for (double accel : {0.0, 150.0}) {  // rad/s2: the phase is quadratic in time, the orders stay exact
    std::vector<double> theta, y;
    for (int k = 0; k <= 4000; ++k) {
      const double t = k * 1e-4;
      const double th = 60.0 * t + 0.5 * accel * t * t;
      theta.push_back(th);
      y.push_back(3.0 + 2.0 * std::sin(25 * th + 0.3) + 0.5 * std::cos(50 * th) + 0.1 * std::sin(75 * th - 1.0) +
                  0.05 * std::sin(24 * th));  // a sideband: not one of the orders fitted
    }
    INFO("accel " << accel);
    const auto a = OrderAmplitudes(y, theta, 0, 4000, {25, 50, 75});
    CHECK(a[0] == Approx(2.0).epsilon(2e-3));
    CHECK(a[1] == Approx(0.5).epsilon(2e-3));
    CHECK(a[2] == Approx(0.1).epsilon(1e-2));
  }
  // nothing in the window: zeros, not NaN
  CHECK(OrderAmplitudes({}, {}, 0, 0, {1.0}) == std::vector<double>{0.0});
}

TEST_CASE("the order spectrum resampled on the phase: lines at their orders while the speed varies", "[orders]") {
  // 8 whole revolutions under a run-up; orders 25 and 50 and a sideband at 25.5 (the gear of
  // a 2:1 pair turning at half the pinion's speed), sampled in time at 10 kHz
  std::vector<double> theta, y;
  for (int k = 0; k <= 10000; ++k) {
    const double t = k * 1e-4;
    theta.push_back(30.0 * t + 20.0 * t * t);
    y.push_back(5.0 + 2.0 * std::sin(25 * theta.back()) + 0.5 * std::cos(50 * theta.back() + 1.0) +
                0.2 * std::sin(25.5 * theta.back()));
  }
  const auto s = ComputeOrderSpectrum(y, theta, 0, 10000, 256, 60.0);
  REQUIRE(s.revolutions == 7.0);  // 50 rad of turning: 7 whole revolutions
  auto at = [&](double order) {
    double best = 0;
    for (std::size_t j = 0; j < s.order.size(); ++j)
      if (std::fabs(s.order[j] - order) < 0.5 / s.revolutions) best = std::max(best, s.amplitude[j]);
    return best;
  };
  CHECK(at(25) == Approx(2.0).epsilon(0.02));
  CHECK(at(50) == Approx(0.5).epsilon(0.03));
  CHECK(at(0) < 1e-9);  // the mean is removed
  CHECK(at(37) < 0.02);  // nothing between the lines
  CHECK(s.order.back() <= 60.0);
  // a shaft that stops turning has no order spectrum
  std::vector<double> still(100, 1.0);
  CHECK(ComputeOrderSpectrum(still, still, 0, 99, 64, 10).order.empty());
}

TEST_CASE("a signal linear in the phase resamples exactly (the ramp closed form)", "[orders]") {
  std::vector<double> theta, y;
  for (int k = 0; k <= 10000; ++k) {
    const double t = k * 1e-4;
    theta.push_back(30.0 * t + 20.0 * t * t);
    y.push_back(2.0 * theta.back() + 1.0);
  }
  const int spr = 256;
  const auto s = ComputeOrderSpectrum(y, theta, 0, 10000, spr, 60.0);
  REQUIRE(s.revolutions == 7.0);
  // r_i = 1 + 2 theta_0 + c i with c = 2 * 2 pi / spr: bin j of a ramp, 2 |X_j| / n = c / sin(pi j / n)
  const double n = 7.0 * spr, c = 2.0 * 6.283185307179586 / spr;
  for (std::size_t j = 1; j < 20; ++j)
    CHECK(s.amplitude[j] == Approx(c / std::sin(3.141592653589793 * static_cast<double>(j) / n)).epsilon(1e-9));
}

TEST_CASE("the excited orders: mesh orders, further harmonics, long-period terms, and their common period", "[orders]") {
  const Config c = LoadConfig(testing::SourcePath("configs/examples/te_spectrum.yaml"));
  const ExcitedOrders e = ExcitedOrdersOf(c.gear);
  CHECK(e.mesh == std::vector<double>{25, 50, 75});
  // the gear's runout is order 25/50 of the pinion, the pinion's eccentricity order 1; both
  // repeat after 2 pinion revolutions (the gear's one)
  CHECK(e.others == std::vector<double>{0.5, 1.0});
  CHECK(e.period_revs == 2);
  // the paper's pair: stiffness orders 1 and 2 are mesh orders already
  const ExcitedOrders nominal = ExcitedOrdersOf(testing::Nominal().gear);
  CHECK(nominal.others.empty());
  CHECK(nominal.period_revs == 1);
  // a 25:37 pair's gear term repeats after 37 pinion revolutions
  GearParams g = c.gear;
  g.teeth_gear = 37;
  CHECK(ExcitedOrdersOf(g).period_revs == 37);
  g.te_harmonics.push_back({5, 1e-6, 0.0});
  CHECK(ExcitedOrdersOf(g).others.back() == 125.0);
}

namespace {
// the phase of a run-up through 1000 rpm at 10 kHz (8 samples per period of order 75), and
// a TE-like signal of known lines on it: mesh orders 12 / 4 / 1.5, a gear runout (order 0.5)
// of 15 and a pinion eccentricity (order 1) of 5
struct KnownLines {
  std::vector<double> theta, y;
  KnownLines(double t0, double t1) {
    for (double t = t0; t <= t1 + 1e-12; t += 1e-4) {
      const double th = 80.0 * t + 60.0 * t * t;  // 104.7 rad/s at t = 0.2 s: 1000 rpm
      theta.push_back(th);
      y.push_back(12.0 * std::sin(25 * th) + 4.0 * std::sin(50 * th + 0.6) + 1.5 * std::sin(75 * th - 1.1) +
                  15.0 * std::sin(0.5 * th) + 5.0 * std::sin(th + 1.0));
    }
  }
};
}  // namespace

TEST_CASE("the order spectrum reads every line within 0.1 %: a high-order interpolant over whole periods", "[orders]") {
  const KnownLines s(0.2, 0.5);  // 5.8 pinion revolutions: 4 taken, 2 periods of the runout
  const auto sp = ComputeOrderSpectrum(s.y, s.theta, 0, s.y.size() - 1, 1024, 100.0, 2);
  REQUIRE(sp.revolutions == 4.0);
  auto at = [&](double order) { return sp.amplitude.at(static_cast<std::size_t>(std::lround(order * sp.revolutions))); };
  // a linear interpolant reads order 75 about 4 % low here; leakage of the runout over 3 or 5
  // revolutions moves the mesh lines by ~0.5 %
  CHECK(at(25) == Approx(12.0).epsilon(1e-3));
  CHECK(at(50) == Approx(4.0).epsilon(1e-3));
  CHECK(at(75) == Approx(1.5).epsilon(1e-3));
  CHECK(at(0.5) == Approx(15.0).epsilon(1e-3));
  CHECK(at(1.0) == Approx(5.0).epsilon(1e-3));
  CHECK(at(37) < 1e-3);
}

TEST_CASE("the least-squares orders within 0.1 %, with every excited order in the basis", "[orders]") {
  const KnownLines s(0.2, 0.4);  // 4.1 revolutions: not whole ones, of either shaft
  const auto all = OrderAmplitudes(s.y, s.theta, 0, s.y.size() - 1, {25, 50, 75, 0.5, 1.0});
  CHECK(all[0] == Approx(12.0).epsilon(1e-3));
  CHECK(all[1] == Approx(4.0).epsilon(1e-3));
  CHECK(all[2] == Approx(1.5).epsilon(1e-3));
  // the mesh orders alone read the runout's leakage: the order-3 line is off by more than 0.1 %
  const auto mesh_only = OrderAmplitudes(s.y, s.theta, 0, s.y.size() - 1, {25, 50, 75});
  CHECK(std::fabs(mesh_only[2] / 1.5 - 1.0) > 1e-3);
}

TEST_CASE("te_spectrum.yaml: the trial's own TE, analysed, gives the config's amplitudes within 0.1 %", "[orders]") {
  Config c = LoadConfig(testing::SourcePath("configs/examples/te_spectrum.yaml"));
  const TrialOutcome out = RunTrial(c, "baseline", false);
  const Trace& tr = out.result.trace;
  std::vector<double> te(tr.size());
  for (std::size_t k = 0; k < tr.size(); ++k) te[k] = tr.e_m[k] * 1e6;
  const Windows w = c.windows.Effective(c.task);
  const auto range = SamplesBetween(w.mid_start_s, w.mid_end_s, c.sampling, static_cast<long>(tr.size()));
  const auto k0 = static_cast<std::size_t>(range.begin), k1 = static_cast<std::size_t>(range.end);
  const ExcitedOrders e = ExcitedOrdersOf(c.gear);
  const auto sp = ComputeOrderSpectrum(te, tr.theta_avg_rad, k0, k1, 1024, 100.0, e.period_revs);
  REQUIRE(sp.revolutions >= 2.0);
  auto at = [&](double order) { return sp.amplitude.at(static_cast<std::size_t>(std::lround(order * sp.revolutions))); };
  const double expected[][2] = {{25, 12.0}, {50, 4.0}, {75, 1.5}, {0.5, 15.0}, {1.0, 5.0}};
  for (const auto& [order, amp] : expected) {
    INFO("order " << order);
    CHECK(at(order) == Approx(amp).epsilon(1e-3));
  }
  std::vector<double> basis = e.mesh;
  basis.insert(basis.end(), e.others.begin(), e.others.end());
  const auto fit = OrderAmplitudes(std::vector<double>(te.begin() + range.begin, te.begin() + range.end + 1),
                                   std::vector<double>(tr.theta_avg_rad.begin() + range.begin,
                                                       tr.theta_avg_rad.begin() + range.end + 1),
                                   0, static_cast<std::size_t>(range.count() - 1), basis);
  CHECK(fit[0] == Approx(12.0).epsilon(1e-3));
  CHECK(fit[1] == Approx(4.0).epsilon(1e-3));
  CHECK(fit[2] == Approx(1.5).epsilon(1e-3));
}
