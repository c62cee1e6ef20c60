// The Sobol' sequence: its first points against scipy.stats.qmc.Sobol(3, scramble=False)
// (printed by scipy 1.17, written here), and the net properties every Sobol' sequence has:
// 2^m points put one point in each interval k / 2^m of every coordinate, and the first two
// coordinates form a (0, m, 2)-net (one point in every dyadic box of area 2^-m).

#include <catch2/catch.hpp>

#include <set>
#include <stdexcept>

#include "gearilc/experiments/sobol_sequence.hpp"

using gearilc::SobolSequence;

TEST_CASE("the first eight points are scipy's", "[sobol_sequence]") {
  const double want[8][3] = {{0, 0, 0},           {0.5, 0.5, 0.5},     {0.75, 0.25, 0.25},  {0.25, 0.75, 0.75},
                             {0.375, 0.375, 0.625}, {0.875, 0.875, 0.125}, {0.625, 0.125, 0.875}, {0.125, 0.625, 0.375}};
  const SobolSequence s(3);
  for (int n = 0; n < 8; ++n)
    for (int j = 0; j < 3; ++j) CHECK(s.Point(n)[static_cast<std::size_t>(j)] == want[n][j]);
}

TEST_CASE("2^m points stratify every coordinate of all 128 dimensions", "[sobol_sequence]") {
  const SobolSequence s(SobolSequence::kMaxDimensions);
  const int m = 10, n = 1 << m;
  std::vector<std::set<long>> cells(SobolSequence::kMaxDimensions);
  for (long i = 0; i < n; ++i) {
    const auto x = s.Point(i);
    for (std::size_t j = 0; j < x.size(); ++j) {
      REQUIRE(x[j] >= 0.0);
      REQUIRE(x[j] < 1.0);
      cells[j].insert(static_cast<long>(x[j] * n));
    }
  }
  for (const auto& c : cells) CHECK(c.size() == static_cast<std::size_t>(n));
}

TEST_CASE("the first two coordinates are a (0, m, 2)-net", "[sobol_sequence]") {
  const SobolSequence s(2);
  const int m = 8, n = 1 << m;
  for (int a = 0; a <= m; ++a) {
    std::set<std::pair<long, long>> boxes;
    for (long i = 0; i < n; ++i) {
      const auto x = s.Point(i);
      boxes.insert({static_cast<long>(x[0] * (1 << a)), static_cast<long>(x[1] * (1 << (m - a)))});
    }
    CHECK(boxes.size() == static_cast<std::size_t>(n));
  }
}

TEST_CASE("later points of high dimensions are scipy's, each computed on its own", "[sobol_sequence]") {
  // scipy.stats.qmc.Sobol(d=128, scramble=False).random(1001), rows 1000 and 777
  const SobolSequence s(SobolSequence::kMaxDimensions);
  const auto p1000 = s.Point(1000), p777 = s.Point(777);
  CHECK(p1000[1] == 0.0966796875);
  CHECK(p1000[5] == 0.9072265625);
  CHECK(p1000[63] == 0.4462890625);
  CHECK(p1000[127] == 0.5439453125);
  CHECK(p777[2] == 0.1630859375);
  CHECK(p777[40] == 0.7216796875);
  CHECK(p777[100] == 0.8427734375);
  CHECK_THROWS_AS(SobolSequence(0), std::invalid_argument);
  CHECK_THROWS_AS(SobolSequence(129), std::invalid_argument);
  CHECK_THROWS_AS(s.Point(-1), std::invalid_argument);
  CHECK_THROWS_AS(s.Point(SobolSequence::kMaxPoints), std::invalid_argument);
}
