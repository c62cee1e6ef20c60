// Pi_U and Pi_V: idempotent, never violate their bounds, the forward pass of Pi_V.

#include <catch2/catch.hpp>

#include <random>

#include "gearilc/learner/projection.hpp"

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

TEST_CASE("Pi_V is the sequential forward pass, not a symmetric clip", "[learner][projection]") {
  // hand-worked: from 0, steps of at most 0.2 toward 1, 1, then down to -1
  const std::vector<double> u{0.0, 1.0, 1.0, -1.0, -1.0};
  const auto v = ProjectIncrement(u, 0.2);
  const std::vector<double> expect{0.0, 0.2, 0.4, 0.2, 0.0};
  for (std::size_t k = 0; k < u.size(); ++k) CHECK(v[k] == Approx(expect[k]).margin(1e-15));
  CHECK(ProjectAmplitude({-2.0, 0.5, 2.0}, -0.7, 0.7) == std::vector<double>{-0.7, 0.5, 0.7});
}
