// The raised-cosine window w and its plateau P (Eq. 19-20).

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/learner/window.hpp"

using namespace gearilc::learner;

TEST_CASE("raised-cosine window values at the ramp ends", "[learner][window]") {
  const auto win = MakeWindow(20001, 1e4, 0.30, 1.95, 0.05);
  CHECK(win.w[2999] == 0.0);
  CHECK(win.w[3000] == Approx(0.0).margin(1e-15));
  CHECK(win.w[3250] == Approx(0.5).epsilon(1e-12));
  CHECK(win.w[3500] == Approx(1.0).epsilon(1e-15));
  CHECK(win.w[10000] == 1.0);
  CHECK(win.w[19000] == Approx(1.0).epsilon(1e-15));
  CHECK(win.w[19250] == Approx(0.5).epsilon(1e-12));
  CHECK(win.w[19500] == Approx(0.0).margin(1e-15));
  CHECK(win.w[19501] == 0.0);
  CHECK_FALSE(win.plateau[3499]);
  CHECK(win.plateau[3500]);
  CHECK(win.plateau[19000]);
  CHECK_FALSE(win.plateau[19001]);
  for (std::size_t k = 3001; k < 3500; ++k) REQUIRE(win.w[k] > win.w[k - 1]);  // monotone ramp
}

TEST_CASE("the ramps are exactly half cosines, not any monotone ramp", "[learner][window]") {
  // independently: w = (1 - cos(pi s)) / 2 with s the fraction of the rising ramp elapsed
  const double pi = 3.141592653589793;
  const auto win = MakeWindow(20001, 1e4, 0.30, 1.95, 0.05);
  for (int k = 3000; k <= 3500; ++k) {
    const double s = (k / 1e4 - 0.30) / 0.05;
    REQUIRE(win.w[static_cast<std::size_t>(k)] == Approx(0.5 - 0.5 * std::cos(pi * s)).margin(1e-12));
  }
  for (int k = 19000; k <= 19500; ++k) {
    const double s = (k / 1e4 - 1.90) / 0.05;
    REQUIRE(win.w[static_cast<std::size_t>(k)] == Approx(0.5 + 0.5 * std::cos(pi * s)).margin(1e-12));
  }
  // a quarter into the ramp a linear ramp gives 0.25; the raised cosine gives 0.146
  CHECK(win.w[3125] == Approx(0.1464466094).epsilon(1e-9));
}
