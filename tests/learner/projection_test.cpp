// Pi_U and Pi_V: idempotent, never violate their bounds; D_P; the window.

#include <catch2/catch.hpp>

#include <random>

#include "gearilc/learner/dc_removal.hpp"
#include "gearilc/learner/projection.hpp"
#include "gearilc/learner/window.hpp"

using namespace gearilc::learner;

TEST_CASE("Pi_U and Pi_V are idempotent and never violate their bounds", "[learner][projection]") {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> big(0.0, 1.5);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<double> u(2000);
    double walk = 0;
    for (auto& v : u) v = (walk += big(rng) * 0.3) + big(rng);
    const auto pu = ProjectAmplitude(u, -0.7, 0.7);
    const auto pv = ProjectIncrement(pu, 0.2);
    REQUIRE(ProjectAmplitude(pu, -0.7, 0.7) == pu);
    REQUIRE(ProjectIncrement(pv, 0.2) == pv);
    REQUIRE(MaxAbs(pu) <= 0.7);
    REQUIRE(MaxAbs(pv) <= 0.7);  // Pi_V keeps the box of Pi_U
    REQUIRE(MaxIncrement(pv) <= 0.2 + 1e-15);
    REQUIRE(pv[0] == pu[0]);  // the forward pass starts at k = 1
  }
}

TEST_CASE("D_P makes the plateau mean zero and leaves every other sample untouched", "[learner][dc]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> d(-1, 1);
  const auto win = MakeWindow(20001, 1e4, 0.30, 1.95, 0.05);
  std::vector<double> u(20001);
  for (auto& v : u) v = 0.3 + d(rng);
  const auto r = RemovePlateauMean(u, win.plateau);
  double sum = 0;
  long n = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    if (win.plateau[k]) {
      sum += r[k];
      ++n;
    } else {
      REQUIRE(r[k] == u[k]);
    }
  }
  CHECK(n == 15501);  // 0.35 .. 1.90 s at 10 kHz, both ends included
  CHECK(std::fabs(sum / n) < 1e-14);
}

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
