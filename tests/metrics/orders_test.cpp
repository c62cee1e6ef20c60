// Order amplitudes by projection on the rotation phase, against signals built from orders.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/metrics/orders.hpp"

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
