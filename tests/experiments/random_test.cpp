// The deterministic generator and our own transforms: moments on a million draws, and
// streams that depend only on (seed, stream).

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/random.hpp"

using gearilc::Random;

TEST_CASE("normal and half-normal moments on a million draws", "[random]") {
  Random rng(2026, 7);
  const int n = 1000000;
  double s = 0, s2 = 0, h = 0, h2 = 0, u = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    s += x;
    s2 += x * x;
  }
  for (int i = 0; i < n; ++i) {
    const double x = rng.HalfNormal();
    REQUIRE(x >= 0.0);
    h += x;
    h2 += x * x;
  }
  for (int i = 0; i < n; ++i) u += rng.Uniform();
  const double mean = s / n, var = s2 / n - mean * mean;
  // standard errors: 1e-3 for the mean, 1.4e-3 for the variance; allow 5 of them
  CHECK(std::fabs(mean) < 5e-3);
  CHECK(std::fabs(var - 1.0) < 7e-3);
  const double hm = h / n, hv = h2 / n - hm * hm;
  CHECK(std::fabs(hm - std::sqrt(2.0 / M_PI)) < 5e-3);  // E|Z| = sqrt(2/pi)
  CHECK(std::fabs(hv - (1.0 - 2.0 / M_PI)) < 5e-3);     // Var|Z| = 1 - 2/pi
  CHECK(std::fabs(u / n - 0.5) < 2e-3);
}

TEST_CASE("a stream depends only on (seed, stream)", "[random]") {
  Random a(5, 3), b(5, 3), c(5, 4), d(6, 3);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.Next();
    REQUIRE(x == b.Next());
    REQUIRE(x != c.Next());
    REQUIRE(x != d.Next());
  }
  // fixed values from an independent implementation: Vigna's SplitMix64 written in Python
  // (state = mix(seed ^ mix(stream + golden)); next = mix(state += golden)), run once
  Random r(1, 0);
  CHECK(r.Next() == 0x85c61a300ec70fa1ULL);
  CHECK(r.Next() == 0x4952c2a6e1ef0b78ULL);
  CHECK(r.Next() == 0xf30f1e318359884bULL);
  Random s(2026, 7);
  CHECK(s.Next() == 0xf242361e16c835a8ULL);
  CHECK(s.Next() == 0x6f8b989992a7280eULL);
  // Box-Muller on the first two draws of (5, 3), by the same Python: r cos a, then r sin a
  Random n(5, 3);
  CHECK(n.Normal() == Approx(1.1243827643564852).epsilon(1e-15));
  CHECK(n.Normal() == Approx(-1.4308907788829954).epsilon(1e-15));
}
