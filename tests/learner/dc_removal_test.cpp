// D_P (Eq. 20): the plateau mean removed from the plateau samples only.

#include <catch2/catch.hpp>

#include <random>

#include "gearilc/learner/dc_removal.hpp"
#include "gearilc/learner/window.hpp"

using namespace gearilc::learner;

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

TEST_CASE("D_P on a hand-worked case, and an empty plateau leaves u alone", "[learner][dc]") {
  const std::vector<bool> p{false, true, true, true, false};
  const auto r = RemovePlateauMean({5.0, 1.0, 2.0, 6.0, 7.0}, p);  // plateau mean 3
  CHECK(r == std::vector<double>{5.0, -2.0, -1.0, 3.0, 7.0});
  CHECK(RemovePlateauMean({1.0, 2.0}, {false, false}) == std::vector<double>{1.0, 2.0});
}
