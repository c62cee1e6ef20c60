// The periodic curve: linear and periodic-spline interpolation through tabulated points,
// against functions whose interpolants are known exactly.

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/model/periodic_curve.hpp"

using namespace gearilc;

namespace {
constexpr double kTwoPi = 6.283185307179586;

std::vector<CurvePoint> Sampled(int n, double (*f)(double), double x0 = 0.0) {
  std::vector<CurvePoint> p;
  for (int i = 0; i < n; ++i) {
    const double x = x0 + kTwoPi * i / n;
    p.push_back({x, f(x)});
  }
  return p;
}
double Wave(double x) { return 3.0 + std::cos(x) + 0.5 * std::sin(3.0 * x + 0.2); }
}  // namespace

TEST_CASE("linear interpolation is exact at the points and linear between them, across the wrap", "[periodic_curve]") {
  const std::vector<CurvePoint> p = {{0.0, 1.0}, {2.0, 3.0}, {4.0, 2.0}};
  const PeriodicCurve c(p, kTwoPi, Interpolation::kLinear);
  CHECK(c.Value(0.0) == 1.0);
  CHECK(c.Value(1.0) == Approx(2.0));
  CHECK(c.Value(3.0) == Approx(2.5));
  // the wrap interval: from (4, 2) to (2 pi, 1)
  const double mid = 0.5 * (4.0 + kTwoPi);
  CHECK(c.Value(mid) == Approx(1.5));
  CHECK(c.Value(mid + kTwoPi) == Approx(1.5));
  CHECK(c.Value(mid - 3 * kTwoPi) == Approx(1.5));
  CHECK(c.Slope(1.0) == Approx(1.0));
  // the exact mean of the trapezoids
  const double area = 2.0 * 2.0 + 2.0 * 2.5 + (kTwoPi - 4.0) * 1.5;
  CHECK(c.Mean() == Approx(area / kTwoPi).epsilon(1e-14));
  CHECK(c.Min() == 1.0);
  CHECK(c.Max() == 3.0);
}

TEST_CASE("the periodic spline reproduces a trigonometric curve to the order of h^4", "[periodic_curve]") {
  double err64 = 0.0, err128 = 0.0, slope_err = 0.0;
  const PeriodicCurve c64(Sampled(64, Wave), kTwoPi, Interpolation::kCubic);
  const PeriodicCurve c128(Sampled(128, Wave), kTwoPi, Interpolation::kCubic);
  for (int i = 0; i < 5000; ++i) {
    const double x = -1.0 + 9.0 * i / 5000.0;
    err64 = std::max(err64, std::fabs(c64.Value(x) - Wave(x)));
    err128 = std::max(err128, std::fabs(c128.Value(x) - Wave(x)));
    const double d = -std::sin(x) + 1.5 * std::cos(3.0 * x + 0.2);
    slope_err = std::max(slope_err, std::fabs(c128.Slope(x) - d));
  }
  CHECK(err64 < 2e-5);
  CHECK(err64 / err128 > 12.0);  // fourth order: 16 in the limit
  CHECK(slope_err < 1e-4);
  // the mean of the curve is 3 exactly; the spline's exact integral is close to it
  CHECK(c128.Mean() == Approx(3.0).epsilon(1e-9));
}

TEST_CASE("the periodic spline is C2 across the wrap and through non-uniform points", "[periodic_curve]") {
  std::vector<CurvePoint> p = {{0.1, 2.0}, {0.7, 2.5}, {2.0, 1.0}, {2.4, 1.2}, {4.5, 3.0}, {5.9, 2.2}};
  const PeriodicCurve c(p, kTwoPi, Interpolation::kCubic);
  for (const auto& q : p) CHECK(c.Value(q.x) == Approx(q.y).epsilon(1e-13));
  // continuity of value and slope at every point, the wrap included (0.1 + 2 pi)
  const double h = 1e-7;
  for (double x : {0.7, 2.0, 2.4, 4.5, 5.9, 0.1 + kTwoPi}) {
    CHECK(c.Value(x - h) == Approx(c.Value(x + h)).margin(1e-6));
    CHECK(c.Slope(x - h) == Approx(c.Slope(x + h)).margin(1e-5));
  }
  // the mean by quadrature equals the closed-form mean
  double sum = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) sum += c.Value(0.1 + kTwoPi * (i + 0.5) / n);
  CHECK(sum / n == Approx(c.Mean()).epsilon(1e-9));
}

TEST_CASE("a closing row one period past the first is dropped; bad tables are refused", "[periodic_curve]") {
  auto p = Sampled(8, Wave);
  p.push_back({kTwoPi, Wave(0.0)});
  CHECK_FALSE(PeriodicCurve::CheckPoints(p, kTwoPi));
  CHECK(PeriodicCurve::Normalise(p, kTwoPi).size() == 8);
  auto wrong_close = p;
  wrong_close.back().y += 1.0;
  REQUIRE(PeriodicCurve::CheckPoints(wrong_close, kTwoPi));
  CHECK(PeriodicCurve::CheckPoints(wrong_close, kTwoPi)->row == 8);
  // half a period is not a period
  std::vector<CurvePoint> half;
  for (int i = 0; i < 10; ++i) half.push_back({0.3 * i, 1.0});
  REQUIRE(PeriodicCurve::CheckPoints(half, kTwoPi));
  CHECK(PeriodicCurve::CheckPoints(half, kTwoPi)->message.find("span one whole period") != std::string::npos);
  auto back = Sampled(8, Wave);
  std::swap(back[3], back[4]);
  REQUIRE(PeriodicCurve::CheckPoints(back, kTwoPi));
  CHECK(PeriodicCurve::CheckPoints(back, kTwoPi)->row == 4);
  auto nan = Sampled(8, Wave);
  nan[5].y = std::nan("");
  REQUIRE(PeriodicCurve::CheckPoints(nan, kTwoPi));
  CHECK(PeriodicCurve::CheckPoints(nan, kTwoPi)->column == 1);
  auto longer = Sampled(8, Wave);
  longer.push_back({7.0, 1.0});
  CHECK(PeriodicCurve::CheckPoints(longer, kTwoPi));
}

TEST_CASE("a cubic curve's extremes lie between its points, found by a dense scan", "[periodic_curve]") {
  std::vector<CurvePoint> p;
  for (int i = 0; i < 8; ++i) {
    const double x = 6.283185307179586 * i / 8;
    p.push_back({x, 3.0 + std::cos(x) + 0.5 * std::sin(3.0 * x + 0.2)});
  }
  const PeriodicCurve c(p, 6.283185307179586, Interpolation::kCubic);
  double lo = 1e300, hi = -1e300;
  for (int i = 0; i < 100000; ++i) {
    const double v = c.Value(6.283185307179586 * i / 100000.0);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  double plo = 1e300, phi = -1e300;
  for (const auto& q : p) plo = std::min(plo, q.y), phi = std::max(phi, q.y);
  INFO("points " << plo << " .. " << phi << ", dense " << lo << " .. " << hi << ", Min/Max " << c.Min() << " .. " << c.Max());
  CHECK(c.Min() == Approx(lo).epsilon(1e-3));
  CHECK(c.Max() == Approx(hi).epsilon(1e-3));
}
