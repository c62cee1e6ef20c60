// gearsim modes on the paper's pair against its closed form, and the invariants of any
// drivetrain's modes (one rigid-body mode, strain energy fractions summing to one).

#include <catch2/catch.hpp>

#include <cmath>

#include "gearilc/experiments/modes.hpp"
#include "test_support.hpp"

using namespace gearilc;

TEST_CASE("the paper's pair has one mode at sqrt(k_m / m_eq), its strain energy in the mesh", "[modes]") {
  const double kPi = 3.141592653589793;
  const double rb = 3e-3 / 2.0 * std::cos(20.0 * kPi / 180.0), rp = 25 * rb, rg = 50 * rb;
  const double Jp = 0.0280625, Jg = 0.11225, m_eq = Jp * Jg / (Jp * rg * rg + Jg * rp * rp);
  const auto r = RunModes(testing::Nominal());
  REQUIRE(r.modes.size() == 2);
  CHECK(r.modes[0].frequency_Hz == 0.0);
  CHECK(r.modes[1].frequency_Hz == Approx(std::sqrt(2.5e8 / m_eq) / (2 * kPi)).epsilon(1e-12));
  CHECK(r.modes[1].damping_ratio == Approx(4783.0 / (2 * std::sqrt(2.5e8 * m_eq))).epsilon(1e-12));
  REQUIRE(r.modes[1].strain_energy.size() == 1);
  CHECK(r.modes[1].strain_energy[0].second == Approx(1.0));
  // the relative mode: pinion and gear turn against each other, J_p theta_p r_g = J_g theta_g r_p... in the
  // mass-orthogonal sense: J_p phi_p + J_g phi_g (r_p / r_g) = 0
  const auto& phi = r.modes[1].shape;
  CHECK(Jp * phi[0] + Jg * phi[1] * rp / rg == Approx(0.0).margin(1e-12));
  REQUIRE(r.meshes.size() == 1);
  CHECK(r.meshes[0].mesh_Hz_per_task_rpm == Approx(25.0 / 60.0));
  CHECK(r.task_max_rpm == Approx(1000.0).epsilon(1e-9));
}

TEST_CASE("a drivetrain's modes: one rigid-body mode, energy fractions summing to one", "[modes]") {
  const auto r = RunModes(LoadConfig(testing::SourcePath("configs/examples/two_stage.yaml")));
  int rigid = 0;
  for (const auto& m : r.modes) {
    if (m.frequency_Hz == 0.0) {
      ++rigid;
      continue;
    }
    double sum = 0.0;
    for (const auto& [name, f] : m.strain_energy) sum += f;
    CHECK(sum == Approx(1.0).epsilon(1e-12));
    CHECK(m.damping_ratio > 0.0);
  }
  CHECK(rigid == 1);
  REQUIRE(r.meshes.size() == 2);
  CHECK(r.meshes[1].mesh_Hz_per_task_rpm == Approx(20.0 * 0.5 / 60.0));  // p2 turns at half the motor's speed
}
