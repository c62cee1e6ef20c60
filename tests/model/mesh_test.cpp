// The mesh law as the paper writes it (Eq. 5-14): dead zone, contact flag, flank, clip,
// damping only in contact, the stiffness floor and the two phases.

#include <catch2/catch.hpp>

#include <random>

#include "gearilc/model/mesh.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("no force inside the dead zone, whatever the velocity and damping", "[mesh]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> gap(-150e-6, 150e-6), rate(-5.0, 5.0);
  for (int i = 0; i < 10000; ++i) {
    const auto c = mesh::UnilateralContact(gap(rng), rate(rng), 150e-6, 2.5e8, 4783.0, 1.0e6);
    REQUIRE(c.I_c == 0);
    REQUIRE(c.F_n_N == 0.0);
    REQUIRE(c.F_mesh_N == 0.0);
  }
}

TEST_CASE("normal force is never negative and tensile trial forces are clipped", "[mesh]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> gap(-400e-6, 400e-6), rate(-20.0, 20.0);
  int clipped = 0;
  for (int i = 0; i < 20000; ++i) {
    const auto c = mesh::UnilateralContact(gap(rng), rate(rng), 150e-6, 2.5e8, 4783.0, 0.0);
    REQUIRE(c.F_n_N >= 0.0);
    REQUIRE(c.F_mesh_N == Approx(c.s_c * c.F_n_N));
    if (c.I_c == 1 && c.trial_force_N < 0) {
      ++clipped;
      REQUIRE(c.F_n_N == 0.0);  // in contact (I_c = 1) yet no force
    }
  }
  REQUIRE(clipped > 100);  // the sample did reach the clip
}

TEST_CASE("flank sign follows the side of the dead zone", "[mesh]") {
  const double b = 150e-6, k = 2.5e8;
  auto pos = mesh::UnilateralContact(160e-6, 0.0, b, k, 0.0, 0.0);
  CHECK(pos.s_c == 1);
  CHECK(pos.F_mesh_N == Approx(k * 10e-6));
  auto neg = mesh::UnilateralContact(-160e-6, 0.0, b, k, 0.0, 0.0);
  CHECK(neg.s_c == -1);
  CHECK(neg.F_mesh_N == Approx(-k * 10e-6));  // pushes x_rel back towards the dead zone
  CHECK(mesh::DeadZone(160e-6, b) == Approx(10e-6));
  CHECK(mesh::DeadZone(-160e-6, b) == Approx(-10e-6));
  CHECK(mesh::DeadZone(100e-6, b) == 0.0);
}

TEST_CASE("contact damping acts only in contact, and along the compression rate", "[mesh]") {
  const double b = 150e-6, k = 2.5e8, c = 4783.0;
  // compressing the positive flank adds c * rate; the negative flank compresses with negative rate
  auto p = mesh::UnilateralContact(160e-6, 0.1, b, k, c, 0.0);
  CHECK(p.F_n_N == Approx(k * 10e-6 + c * 0.1));
  auto n = mesh::UnilateralContact(-160e-6, -0.1, b, k, c, 0.0);
  CHECK(n.F_n_N == Approx(k * 10e-6 + c * 0.1));
  // c_sep never produces force (Eq. 14 multiplies by I_c)
  auto f = mesh::UnilateralContact(0.0, 3.0, b, k, c, 1.0e9);
  CHECK(f.F_n_N == 0.0);
}

TEST_CASE("stiffness floor clips the harmonic sum at k_min", "[mesh]") {
  GearParams g;
  g.mesh_stiffness_N_per_m = 1.0e8;
  g.stiffness_floor_ratio = 0.5;
  g.harmonics = {{1, 0.8e8, 0.0}};
  CHECK(mesh::RawStiffness(g, 3.141592653589793) == Approx(0.2e8));
  CHECK(mesh::Stiffness(g, 3.141592653589793) == Approx(0.5e8));  // floored
  CHECK(mesh::Stiffness(g, 0.0) == Approx(1.8e8));                // unclipped peak
}

TEST_CASE("TVMS phase includes x_rel, TE phase does not", "[mesh]") {
  const Config cfg = testing::Nominal();
  const Derived d = ComputeDerived(cfg.gear);
  const double theta = 0.3, x = 160e-6;
  CHECK(mesh::StiffnessPhase(cfg.gear, d, theta, x) ==
        Approx(25.0 * (theta + x / (d.base_radius_pinion_m + d.base_radius_gear_m))).epsilon(1e-14));
  CHECK(mesh::TePhase(cfg.gear, theta) == Approx(25.0 * theta));
  CHECK(mesh::Te(cfg.gear, theta) == Approx(20e-6 * std::sin(25.0 * theta)));
  CHECK(mesh::TeRate(cfg.gear, theta, 10.0) == Approx(20e-6 * 25.0 * 10.0 * std::cos(25.0 * theta)));
}
